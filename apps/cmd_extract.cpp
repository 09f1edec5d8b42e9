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
  ParamOptions params;
};

int runExtract(const ExtractOptions& opt) {
  LandmarkParams params;
  Status s = opt.params.build(params);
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
  std::ofstream file;
  std::ostream* out = &std::cout;
  if (!opt.output.empty()) {
    file.open(opt.output);
    if (!file) {
      reportError(opt.output, "cannot open for writing");
      return 2;
    }
    out = &file;
  }
  PcdExtractor ex;
  ex.setParams(params);
  Landmarks lm;
  int failures = 0;
  for (const auto& f : files) {
    double t_us = 0;
    int beams = 0;
    s = ex.process(f, lm, t_us, beams);
    if (!s.ok()) {
      reportError(f, s.message);
      ++failures;
      continue;
    }
    io::ScanRecord rec;
    rec.source = std::filesystem::path(f).filename().string();
    rec.scan = 0;  // a PCD file holds one scan
    rec.beams = beams;
    rec.time_us = t_us;
    *out << io::toJsonLine(rec, lm) << '\n';
  }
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
  cmd->add_option("inputs", opt->inputs, "PCD files or directories of them (taken in name order)");
  cmd->add_option("-o,--output", opt->output, "output file (JSON Lines); stdout if omitted");
  cmd->add_flag("--print-config", opt->print_config, "print the effective configuration as YAML and exit");
  opt->params.add(*cmd);
  cmd->callback([opt]() {
    if (opt->inputs.empty() && !opt->print_config) throw CLI::RequiredError("inputs");
    const int rc = runExtract(*opt);
    if (rc != 0) throw CLI::RuntimeError(rc);
  });
}

}  // namespace app
}  // namespace scanfeat
