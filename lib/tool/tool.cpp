#include "tool.hpp"

#include <omp.h>
#include <unistd.h>

#include <csignal>
#include <cmath>
#include <cstring>
#include <cstdio>
#include <ctime>
#include <iostream>
#include <new>
#include <set>

#include "error.hpp"
#include "stages.hpp"

#ifndef DUSTSPH_VERSION
#define DUSTSPH_VERSION "unknown"
#endif

namespace dustsph {

std::string version() { return DUSTSPH_VERSION; }

std::string utc_now() {
  std::time_t t = std::time(nullptr);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&t));
  return buf;
}

namespace {

// What a signal outside collide's time loop does: the temporary files of
// the output go, a line says so, the exit status is 128 + the signal. Only
// async-signal-safe calls; the strings are prepared before the work.
char g_tool_name[64] = "tool";
char g_tmp_paths[2][4096] = {"", ""};
char g_output[4096] = "";
extern "C" void on_signal_exit(int sig) {
  for (auto& p : g_tmp_paths)
    if (p[0]) ::unlink(p);
  auto say = [](const char* s) { ssize_t r = ::write(2, s, std::strlen(s)); (void)r; };
  say(g_tool_name);
  say(sig == SIGINT ? ": interrupted by SIGINT" : ": interrupted by SIGTERM");
  say("; no output written");
  if (g_output[0]) say(" ("), say(g_output), say(")");
  say("\n");
  ::_exit(128 + sig);
}

void copy_into(char* dst, std::size_t n, const std::string& src) {
  std::snprintf(dst, n, "%s", src.c_str());
}

// The key table as Markdown, for docs/scenes.md.
void print_keys() {
  std::cout << "| key | type | default | range | unit | set by | read by | meaning |\n"
               "|---|---|---|---|---|---|---|---|\n";
  Scene defaults;
  for (const auto& k : Scene::keys()) {
    const char* type = k.type == KeyType::Real ? "real" : k.type == KeyType::Integer ? "integer"
                       : k.type == KeyType::Boolean ? "boolean" : k.type == KeyType::String ? "string" : "real array";
    std::string def = std::string(k.default_ref).empty() ? defaults.literal(k.name) : std::string("= ") + k.default_ref;
    std::string range;
    if (k.type == KeyType::Real || k.type == KeyType::Integer || k.type == KeyType::RealList) {
      auto fmt = [](double v) {
        if (std::isinf(v)) return std::string(v > 0 ? "inf" : "-inf");
        char b[32];
        std::snprintf(b, sizeof b, "%g", v);
        return std::string(b);
      };
      range = std::string(k.min_open ? "(" : "[") + fmt(k.min) + ", " + fmt(k.max) + (k.max_open ? ")" : "]");
    } else if (k.type == KeyType::String && std::string(k.choices).size()) {
      range = k.choices;
      for (auto& c : range)
        if (c == '|') c = ',';
    }
    std::cout << "| `" << k.name << "` | " << type << " | `" << def << "` | " << range << " | " << k.unit << " | "
              << key_owner(k.name) << " | " << key_readers(k.name) << " | " << k.doc << " |\n";
  }
}
}  // namespace

Tool::Tool(std::string name, std::string summary, Input input)
    : name_(std::move(name)), input_kind_(input), app_(std::move(summary), name_) {
  if (input_kind_ == Input::One) app_.add_option("INPUT", input_, "input particle file (HDF5)")->required();
  app_.add_option("-o,--output", output_, "output file (HDF5)")->required();
  app_.add_option("-c,--config", config_, "scene file (TOML)");
  app_.add_option("-s,--set", sets_, "override one scene key: --set key=value (repeatable)");
  app_.add_flag("-f,--force", force_, "overwrite an existing output");
  app_.add_flag("-q,--quiet", quiet_, "no progress messages");
  app_.add_flag("--list-keys", list_keys_, "print every scene key with its default and range, and exit");
  app_.set_version_flag("--version", std::string(name_) + " " + version());
}

int Tool::run(int argc, char** argv, const std::function<void(Tool&)>& body) {
  for (int i = 0; i < argc; ++i) command_line_ += (i ? " " : "") + std::string(argv[i]);
  start_time_ = utc_now();
  // --list-keys needs no other option.
  for (int i = 1; i < argc; ++i)
    if (std::string(argv[i]) == "--list-keys") {
      print_keys();
      return 0;
    }
  try {
    app_.parse(argc, argv);
  } catch (const CLI::CallForHelp&) {
    std::cout << app_.help();
    return 0;
  } catch (const CLI::CallForVersion&) {
    std::cout << name_ << " " << version() << "\n";
    return 0;
  } catch (const CLI::ParseError& e) {
    std::cerr << name_ << ": error: " << e.what() << " (usage: see " << name_ << " --help)\n";
    return 2;
  }
  copy_into(g_tool_name, sizeof g_tool_name, name_);
  if (!output_.empty()) {
    // The temporary names of write_atomically (particle_io.cpp).
    const std::string suffix = ".tmp-" + std::to_string(::getpid());
    copy_into(g_output, sizeof g_output, output_);
    copy_into(g_tmp_paths[0], sizeof g_tmp_paths[0], output_ + suffix);
    copy_into(g_tmp_paths[1], sizeof g_tmp_paths[1], xdmf_path(output_) + suffix);
  }
  std::signal(SIGINT, on_signal_exit);
  std::signal(SIGTERM, on_signal_exit);
  try {
    body(*this);
    return 0;
  } catch (const PlannedStop& e) {
    std::cerr << name_ << ": stopped: " << e.what();
    if (!e.where().empty()) std::cerr << " (" << e.where() << ")";
    std::cerr << "\n";
    return 0;
  } catch (const Interrupted& e) {
    std::cerr << name_ << ": interrupted: " << e.what();
    if (!e.where().empty()) std::cerr << " (" << e.where() << ")";
    std::cerr << "\n";
    return 128 + e.signal();
  } catch (const UsageError& e) {
    std::cerr << name_ << ": error: " << e.what() << " (" << (e.where().empty() ? "usage" : e.where()) << ")\n";
    return 2;
  } catch (const Error& e) {
    std::cerr << name_ << ": error: " << e.what();
    if (!e.where().empty()) std::cerr << " (" << e.where() << ")";
    std::cerr << "\n";
  } catch (const std::bad_alloc&) {
    std::cerr << name_ << ": error: out of memory\n";
  } catch (const std::exception& e) {
    std::cerr << name_ << ": error: " << e.what() << " (internal)\n";
  }
  return 1;
}

Scene Tool::stored_scene(const std::string& stored) const {
  Scene s;
  if (!stored.empty()) s.merge_text(stored, input_.empty() ? "input file" : input_ + ":/parameters", Source::Stored);
  return s;
}

Scene Tool::scene(const std::string& stored) const {
  Scene s = stored_scene(stored);
  if (!config_.empty()) s.merge_file(config_);
  std::set<std::string> seen;
  for (const auto& a : sets_) {
    std::string key = a.substr(0, a.find('='));
    if (!seen.insert(key).second) throw UsageError("key '" + key + "' is set twice", "--set");
    s.set(a);
  }
  if (input_kind_ == Input::One && !stored.empty()) check_owned_keys(s, stored_scene(stored), name_, input_);
  return s;
}

void Tool::check_output_path() const {
  std::vector<std::string> inputs;
  if (!input_.empty()) inputs.push_back(input_);
  if (!config_.empty()) inputs.push_back(config_);
  check_output(output_, force_, inputs);
}

Provenance Tool::provenance(std::int64_t seed) const {
  Provenance p;
  p.tool = name_;
  p.version = version();
  p.command_line = command_line_;
  p.start_time = start_time_;
  p.end_time = utc_now();
  p.seed = seed;
  p.threads = omp_get_max_threads();
  return p;
}

void Tool::info(const std::string& message) const {
  if (!quiet_) std::cerr << name_ << ": " << message << "\n";
}

void Tool::warn(const std::string& message) const { std::cerr << name_ << ": warning: " << message << "\n"; }

}  // namespace dustsph
