// rotpatch sweep MESH --param NAME=V1,V2,... --out DIR: a grid of runs (each grid point one
// independent `rotpatch run` subprocess, at most --jobs at a time), then a table and a plot of
// r against the deviation (the trade-off of the paper's Section 4.1). The same grid runs as a
// Slurm job array with DIR/slurm_array.sh and `rotpatch sweep --collect DIR`.

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <sstream>
#include <thread>

#include "cli/cli_common.h"
#include "cli/commands.h"
#include "cli/progress_reporter.h"
#include "cli/run_config.h"
#include "exporters/sweep_report.h"
#include "geometry/core/atomic_file.h"
#include "geometry/core/json_format.h"

extern char** environ;

namespace rotpatch::cli {

namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct SweepOpts {
  std::string mesh;
  std::string out;
  std::vector<std::string> params;
  std::string config;
  int jobs = 0;
  bool planOnly = false;
  std::string collect;
};

struct Parameter {
  std::string name;  ///< as given (a run flag without "--", or a configuration key)
  const ConfigOption* option = nullptr;
  std::vector<std::string> values;
};

std::string pointId(size_t i) {
  std::string digits = std::to_string(i);
  if (digits.size() < 3) digits.insert(0, 3 - digits.size(), '0');
  return "p" + digits;
}

// A value typed as the option expects it (numbers for numbers, true/false for switches).
json typedValue(const ConfigOption& o, const RunConfig& defaults, const std::string& text) {
  const json current = o.get(defaults);
  if (current.is_boolean()) {
    if (text == "true" || text == "1" || text == "yes") return true;
    if (text == "false" || text == "0" || text == "no") return false;
    return text;
  }
  if (current.is_number()) {
    char* end = nullptr;
    const double d = std::strtod(text.c_str(), &end);
    if (!text.empty() && end && *end == '\0') return d;
  }
  return text;
}

Result<std::vector<Parameter>> parseParameters(const std::vector<std::string>& specs,
                                               const RunConfig& base) {
  std::vector<Parameter> out;
  for (const auto& spec : specs) {
    const size_t eq = spec.find('=');
    if (eq == std::string::npos || eq == 0 || eq + 1 == spec.size())
      return Status::invalidInput("--param: expected NAME=V1,V2,..., got '" + spec + "'");
    Parameter p;
    p.name = spec.substr(0, eq);
    for (const auto& o : configOptions())
      if (o.key == p.name || (!o.flag.empty() && o.flag == "--" + p.name)) p.option = &o;
    if (!p.option)
      return Status::invalidInput("--param: '" + p.name +
                                  "' is neither a flag of rotpatch run nor a configuration key "
                                  "(rotpatch config --print lists them)");
    std::stringstream ss(spec.substr(eq + 1));
    std::string v;
    while (std::getline(ss, v, ','))
      if (!v.empty()) p.values.push_back(v);
    if (p.values.empty()) return Status::invalidInput("--param " + p.name + ": no values");
    for (const auto& value : p.values) {
      RunConfig probe = base;
      const std::string problem = p.option->set(probe, typedValue(*p.option, base, value));
      if (!problem.empty()) return Status::invalidInput("--param " + p.name + "=" + value + ": " + problem);
    }
    for (const auto& q : out)
      if (q.option == p.option) return Status::invalidInput("--param " + p.name + ": given twice");
    out.push_back(std::move(p));
  }
  if (out.empty()) return Status::invalidInput("sweep: give at least one --param NAME=V1,V2,...");
  return out;
}

// The grid in order, the last parameter varying fastest.
std::vector<std::vector<std::string>> gridPoints(const std::vector<Parameter>& params) {
  std::vector<std::vector<std::string>> points = {{}};
  for (const auto& p : params) {
    std::vector<std::vector<std::string>> next;
    for (const auto& prefix : points)
      for (const auto& v : p.values) {
        auto q = prefix;
        q.push_back(v);
        next.push_back(std::move(q));
      }
    points = std::move(next);
  }
  return points;
}

std::string selfExecutable() {
  std::error_code ec;
  const fs::path p = fs::read_symlink("/proc/self/exe", ec);
  return ec ? "rotpatch" : p.string();
}

std::string lastLine(const std::string& path) {
  std::ifstream in(path);
  std::string line, last;
  while (std::getline(in, line))
    if (!line.empty()) last = line;
  return last;
}

Status writeText(const std::string& path, const std::string& text) {
  return writeFileAtomically(path, [&](std::ostream& out) {
    out << text;
    return static_cast<bool>(out);
  });
}

// `text` as one single-quoted shell word ('it'\''s').
std::string shellQuoted(const std::string& text) {
  std::string q = "'";
  for (char c : text) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurmScript(const std::string& mesh, const std::string& dir, size_t n, int threads) {
  std::ostringstream s;
  s << "#!/bin/bash\n"
       "# The grid of " << dir << "/sweep.json as a Slurm job array: one task per grid point, each\n"
       "# an independent `rotpatch run` with its configuration " << dir << "/points/<id>.json.\n"
       "# Submit from the directory rotpatch sweep ran in (paths are relative to it):\n"
       "#   sbatch " << dir << "/slurm_array.sh\n"
       "# and when every task has finished, the table and the plot:\n"
       "#   rotpatch sweep --collect " << dir << "\n"
       "#SBATCH --job-name=rotpatch-sweep\n"
       "#SBATCH --array=0-" << (n - 1) << "\n"
       "#SBATCH --cpus-per-task=" << threads << "\n"
       "#SBATCH --time=02:00:00\n"
       "#SBATCH --output=" << dir << "/runs/slurm-%a.log\n"
       "set -euo pipefail\n"
       "ROTPATCH=${ROTPATCH:-rotpatch}\n"
       "id=$(printf 'p%03d' \"$SLURM_ARRAY_TASK_ID\")\n"
       "\"$ROTPATCH\" --quiet run " << shellQuoted(mesh) << " --out " << shellQuoted(dir + "/runs/")
    << "\"$id\" --config " << shellQuoted(dir + "/points/") << "\"$id\".json --threads \"${SLURM_CPUS_PER_TASK:-1}\"\n";
  return s.str();
}

// Reads the plan and whatever runs finished into the table.
Result<exporters::SweepTable> collect(const std::string& dir,
                                      const std::map<std::string, int>& exitCodes) {
  std::ifstream in(dir + "/sweep.json");
  if (!in) return Status::invalidInput(dir + ": not a sweep directory (no sweep.json)");
  json plan;
  try {
    in >> plan;
  } catch (const json::exception&) {
    return Status::invalidInput(dir + "/sweep.json: not valid JSON");
  }
  exporters::SweepTable t;
  for (const auto& p : plan["parameters"]) t.parameters.push_back(p.get<std::string>());
  for (const auto& pt : plan["points"]) {
    exporters::SweepRow row;
    row.id = pt["id"].get<std::string>();
    for (const auto& v : pt["values"]) row.values.push_back(v.get<std::string>());
    const std::string runDir = dir + "/runs/" + row.id;
    const auto code = exitCodes.find(row.id);
    std::ifstream rep(runDir + "/report.json");
    // Exit code 1 is a run that is done but short of a stated target: its files are there.
    const bool shortOfTarget = code != exitCodes.end() && code->second == 1;
    if (code != exitCodes.end() && code->second != 0 && !shortOfTarget) {
      row.status = "exit " + std::to_string(code->second) + ": " + lastLine(runDir + ".log");
    } else if (!rep) {
      row.status = "missing (no " + runDir + "/report.json)";
    } else {
      try {
        json r;
        rep >> r;
        if (Status f = checkFormat(r, "report", runDir + "/report.json"); !f) {
          row.status = f.message();
          t.rows.push_back(std::move(row));
          continue;
        }
        row.np = r.at("n_p");
        row.nf = r.at("n_f");
        row.kf = r.at("k_f");
        row.nt = r.at("n_t");
        row.r = r.at("r");
        row.rmsDeviation = r.at("rms_deviation");
        row.maxDeviation = r.at("max_deviation");
        row.maxKinkDeg = r.at("max_kink_deg");
        row.seconds = r.at("t_seconds");
        row.ok = true;
        row.status = shortOfTarget ? "done, short of a stated target (exit 1)" : "ok";
      } catch (const json::exception&) {
        row.status = "unreadable report.json";
      }
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

int finish(const std::string& dir, const std::map<std::string, int>& exitCodes) {
  auto table = collect(dir, exitCodes);
  if (!table) return reportFailure(table.status());
  Status st = exporters::writeSweepReport(dir, table.value());
  if (!st) return reportFailure(st);
  int failed = 0;
  for (const auto& r : table->rows) failed += !r.ok;
  if (!globalOptions().quiet)
    std::cerr << "rotpatch: sweep: " << table->rows.size() - failed << " of " << table->rows.size()
              << " runs; wrote " << dir << "/{sweep.csv, sweep.md, sweep.png, sweep.svg}" << std::endl;
  std::cout << exporters::sweepMarkdown(table.value());
  return failed == 0 ? kExitOk : kExitFailure;
}

int sweepCommand(const SweepOpts& o) {
  if (!o.collect.empty()) return finish(o.collect, {});
  if (o.mesh.empty() || o.out.empty())
    return reportFailure(Status::invalidInput("sweep: give MESH and --out DIR (or --collect DIR)"));
  std::error_code ec;
  if (!fs::exists(o.mesh, ec)) return reportFailure(Status::io(o.mesh + ": file does not exist"));
  RunConfig base;
  if (!o.config.empty()) {
    Status st = loadConfigFile(base, o.config);
    if (!st) return reportFailure(st);
  }
  auto params = parseParameters(o.params, base);
  if (!params) return reportFailure(params.status());
  if (fs::exists(o.out, ec) && !fs::is_empty(o.out, ec) && !fs::exists(o.out + "/sweep.json", ec))
    return reportFailure(Status::invalidInput(o.out + ": exists and is not a sweep directory (no "
                                              "sweep.json); choose another --out"));
  const auto points = gridPoints(params.value());
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const int jobs = o.jobs > 0 ? o.jobs : static_cast<int>(std::min<size_t>(cores, points.size()));
  const int threads = std::max(1, static_cast<int>(cores) / jobs);

  // The plan: sweep.json, one configuration per point, the Slurm script.
  for (const char* sub : {"", "/points", "/runs"}) {
    Status st = makeDirectories(o.out + sub);
    if (!st) return reportFailure(st);
  }
  json plan;
  plan["mesh"] = o.mesh;
  json names = json::array(), keys = json::array();
  for (const auto& p : params.value()) names.push_back(p.name), keys.push_back(p.option->key);
  plan["parameters"] = names;
  plan["keys"] = keys;
  plan["points"] = json::array();
  for (size_t i = 0; i < points.size(); ++i) {
    RunConfig c = base;
    if (c.pipeline.threads == 0) c.pipeline.threads = threads;
    for (size_t k = 0; k < points[i].size(); ++k) {
      const ConfigOption& opt = *params.value()[k].option;
      opt.set(c, typedValue(opt, base, points[i][k]));
    }
    Status st = writeConfigJson(o.out + "/points/" + pointId(i) + ".json", c);
    if (!st) return reportFailure(st);
    plan["points"].push_back({{"id", pointId(i)}, {"values", points[i]}});
  }
  Status st = writeText(o.out + "/sweep.json", plan.dump(2) + "\n");
  if (st) st = writeText(o.out + "/slurm_array.sh", slurmScript(o.mesh, o.out, points.size(), threads));
  if (!st) return reportFailure(st);
  fs::permissions(o.out + "/slurm_array.sh", fs::perms::owner_exec | fs::perms::group_exec,
                  fs::perm_options::add, ec);
  if (o.planOnly) {
    if (!globalOptions().quiet)
      std::cerr << "rotpatch: sweep: planned " << points.size() << " runs in " << o.out
                << " (sbatch " << o.out << "/slurm_array.sh, then rotpatch sweep --collect " << o.out
                << ")" << std::endl;
    return kExitOk;
  }

  // The runs, at most `jobs` at a time, each in its own process group so that Ctrl-C reaches
  // the sweep only, which passes the signal (SIGINT or SIGTERM) on to every running run; a second
  // signal reaches them too (registerChildProcess), so that they end with the sweep.
  installInterruptHandler();
  const std::string self = selfExecutable();
  std::map<pid_t, std::string> running;
  std::map<std::string, int> exitCodes;
  size_t next = 0, done = 0;
  bool forwarded = false;
  while (next < points.size() || !running.empty()) {
    if (interruptRequested() && !forwarded) {
      for (const auto& r : running) ::kill(r.first, interruptSignal());
      forwarded = true;
    }
    while (!interruptRequested() && next < points.size() && static_cast<int>(running.size()) < jobs) {
      const std::string id = pointId(next++);
      const std::string log = o.out + "/runs/" + id + ".log";
      std::vector<std::string> args = {self, "run", o.mesh, "--out", o.out + "/runs/" + id,
                                       "--config", o.out + "/points/" + id + ".json"};
      std::vector<char*> argv;
      for (auto& a : args) argv.push_back(a.data());
      argv.push_back(nullptr);
      posix_spawn_file_actions_t actions;
      posix_spawn_file_actions_init(&actions);
      posix_spawn_file_actions_addopen(&actions, 1, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
      posix_spawn_file_actions_adddup2(&actions, 1, 2);
      posix_spawnattr_t attr;
      posix_spawnattr_init(&attr);
      posix_spawnattr_setflags(&attr, POSIX_SPAWN_SETPGROUP);
      posix_spawnattr_setpgroup(&attr, 0);
      pid_t pid = 0;
      const int rc = posix_spawn(&pid, self.c_str(), &actions, &attr, argv.data(), environ);
      posix_spawn_file_actions_destroy(&actions);
      posix_spawnattr_destroy(&attr);
      if (rc != 0) {
        exitCodes[id] = 127;
        continue;
      }
      running[pid] = id;
      registerChildProcess(pid);
    }
    int status = 0;
    const pid_t pid = ::waitpid(-1, &status, WNOHANG);
    if (pid > 0 && running.count(pid)) {
      const std::string id = running[pid];
      running.erase(pid);
      unregisterChildProcess(pid);
      exitCodes[id] = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
      ++done;
      if (!globalOptions().quiet)
        std::cerr << "rotpatch: sweep: " << done << "/" << points.size() << " " << id
                  << (exitCodes[id] == 0 ? " done" : " failed (exit " + std::to_string(exitCodes[id]) + ")")
                  << std::endl;
    } else {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    }
  }
  if (interruptRequested())
    return reportFailure(Status::interrupted("sweep: interrupted; finished runs are in " + o.out +
                                             "/runs (rotpatch sweep --collect " + o.out + ")"));
  return finish(o.out, exitCodes);
}

}  // namespace

void registerSweep(CLI::App& app) {
  auto o = std::make_shared<SweepOpts>();
  auto* cmd = app.add_subcommand(
      "sweep",
      "Run `rotpatch run` over a grid of parameters, in parallel on this machine, and write a "
      "table (DIR/sweep.csv, sweep.md) and a plot of r against the largest deviation (sweep.png, "
      "sweep.svg): the trade-off of Section 4.1. DIR/slurm_array.sh runs the same grid as a Slurm "
      "job array (then rotpatch sweep --collect DIR).");
  cmd->add_option("mesh", o->mesh, "Input surface");
  cmd->add_option("--param", o->params,
                  "NAME=V1,V2,...: a flag of rotpatch run without the dashes (eps-s, wc, delta-s, "
                  "edge-length, ...) or a configuration key (segmentation.eps_s); repeat for a grid");
  cmd->add_option("--out", o->out, "Sweep directory: runs/<id>/ per grid point, the table and the plot");
  cmd->add_option("--config", o->config, "Base configuration of every run (TOML or JSON)");
  cmd->add_option("--jobs", o->jobs, "Runs at a time (default: the number of cores)")
      ->check(CLI::Range(1, 1024));
  cmd->add_flag("--plan-only", o->planOnly,
                "Write the plan, the configurations and slurm_array.sh without running");
  cmd->add_option("--collect", o->collect,
                  "Only build the table and the plot from the finished runs of a sweep directory");
  cmd->callback([o] { exitCode() = sweepCommand(*o); });
}

}  // namespace rotpatch::cli
