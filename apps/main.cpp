// SPDX-License-Identifier: BSD-3-Clause
// scanfeat: natural landmarks from 2D laser scans.
#include <csignal>
#include <iostream>

#include <pcl/console/print.h>

#include "common.h"

int main(int argc, char** argv) {
  // The app reports problems itself, naming the file; PCL's own console messages would repeat them.
  pcl::console::setVerbosityLevel(pcl::console::L_ALWAYS);
  std::ios::sync_with_stdio(false);  // output goes through std::cout only
  // A closed output pipe is an error to report (EPIPE), not a reason to die mid-line.
  std::signal(SIGPIPE, SIG_IGN);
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
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  return 0;
}
