// SPDX-License-Identifier: BSD-3-Clause
// scanfeat: natural landmarks from 2D laser scans.
#include <cerrno>
#include <csignal>
#include <cstring>
#include <iostream>

#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <pcl/console/print.h>

#include "common.h"

int main(int argc, char** argv) {
  // The app reports problems itself, naming the file; PCL's own console messages would repeat them.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::ios::sync_with_stdio(false);  // output goes through std::cout only
  // A closed output pipe is an error to report (EPIPE), not a reason to die mid-line.
  std::signal(SIGPIPE, SIG_IGN);
#ifdef __GLIBC__
  // Buffers of a MB or more come from and go back to the system: glibc otherwise raises the
  // threshold to the largest block freed, and each worker's arena then keeps a huge scan's
  // buffers (10^6 beams: ~170 MB a thread) for the rest of the run.
  mallopt(M_MMAP_THRESHOLD, 1 << 20);
#endif
  CLI::App app{
      "scanfeat: natural landmarks (lines, circles, corners, edges) with covariances from 2D laser "
      "scans"};
  app.require_subcommand(1);
  scanfeat::app::setupExtract(app);
  scanfeat::app::setupSimulate(app);
  scanfeat::app::setupEvaluate(app);
  scanfeat::app::setupSegment(app);
  scanfeat::app::setupRender(app);
  scanfeat::app::setupReport(app);
  scanfeat::app::setupRepeatability(app);
  scanfeat::app::setupSlam(app);
  // Tables and configurations go to std::cout: a write error there (a full disk) is reported
  // too, and a closed pipe ends the run with the documented status.
  auto finish = [](int rc) {
    std::cout.flush();
    if (!std::cout) {
      scanfeat::app::reportError("<stdout>", std::string("write failed: ") + std::strerror(errno));
      return rc == 0 ? 2 : rc;
    }
    return rc;
  };
  try {
    app.parse(argc, argv);
  } catch (const CLI::RuntimeError& e) {
    return finish(e.get_exit_code());  // a command's own status (2, 130), already reported
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    if (rc == 0) return 0;  // --help
    scanfeat::app::suggest(app, argc, argv);
    return 2;  // every usage error
  }
  return finish(0);
}
