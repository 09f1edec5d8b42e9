// scanfeat extract: landmarks of PCD scans as JSON Lines.
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "common.h"
#include "scanfeat/io/config.h"
#include "scanfeat/io/json.h"

namespace scanfeat {
namespace app {

namespace {

struct ExtractOptions {
  std::vector<std::string> inputs;
  std::string output;
  bool print_config = false;
  std::string segmenter;
  std::string topic;
  bool ellipses = false;
  ParamOptions params;
};

int runExtract(const ExtractOptions& opt) {
  LandmarkParams params;
  Status s = opt.params.build(params);
  if (opt.ellipses) params.circles.ellipses = true;
  if (s.ok() && !opt.segmenter.empty() && !segmenterFromName(opt.segmenter, params.segmenter.kind))
    s = Status::error(StatusCode::invalid_parameter, "unknown segmenter '" + opt.segmenter + "'");
  if (!s.ok()) {
    std::cerr << "scanfeat: " << s.message << "\n";
    return 2;
  }
  if (opt.print_config) {
    std::cout << io::paramsToYaml(params);
    return 0;
  }
  std::vector<std::string> files;
  expandInputs(opt.inputs, files);
  int failures_in_scans = 0;
  std::ofstream file;
  std::ostream* out = nullptr;
  if (!openOutput(opt.output, file, out)) return 2;
  ScanExtractor ex;
  ex.setParams(params);
  Landmarks lm;
  int failures = forEachScan(files, [&](const InputScan& in) {
    double t_us = 0;
    Status st = ex.process(in, lm, t_us);
    if (!st.ok()) {
      reportError(where(in), st.message);
      ++failures_in_scans;
      return;
    }
    io::ScanRecord rec;
    rec.source = in.source;
    rec.scan = in.index;
    rec.stamp = in.stamp;
    rec.pose = in.pose;
    rec.beams = static_cast<int>(in.cloud->size());
    rec.time_us = t_us;
    *out << io::toJsonLine(rec, lm) << '\n';
  }, opt.topic);
  failures += failures_in_scans;
  out->flush();
  if (!*out) {
    reportError(opt.output.empty() ? "<stdout>" : opt.output, "write failed");
    return 2;
  }
  return failures ? 2 : 0;
}

}  // namespace

void setupExtract(CLI::App& app) {
  auto opt = std::make_shared<ExtractOptions>();
  CLI::App* cmd = app.add_subcommand("extract", "extract landmarks from PCD scans (files or directories) as JSON Lines");
  cmd->add_option("inputs", opt->inputs, "PCD files, CARMEN logs, ROS bags, or directories of them (taken in name order)");
  cmd->add_option("-o,--output", opt->output, "output file (JSON Lines); stdout if omitted");
  cmd->add_flag("--print-config", opt->print_config, "print the effective configuration as YAML and exit");
  cmd->add_option("--segmenter", opt->segmenter, "first stage: abd, dietmayer, santos, lee, kf, segments or ada (default abd, or the config's)");
  cmd->add_flag("--ellipses", opt->ellipses, "report a curve segment as an ellipse when an ellipse explains it better");
  cmd->add_option("--topic", opt->topic, "ROS bags: the sensor_msgs/LaserScan topic (default: every LaserScan topic)");
  opt->params.add(*cmd);
  cmd->callback([opt]() {
    if (opt->inputs.empty() && !opt->print_config) throw CLI::RequiredError("inputs");
    const int rc = runExtract(*opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
