// SPDX-License-Identifier: MIT
// `fling render DIR --frames 0,10,20 --out pic.png`: a still picture of a result folder's index.html, taken
// by headless Chromium (`--screenshot`), so it works on a server without a display. The page draws its
// first picture before the load event (web/viewer/src/main.js), which is when Chromium takes the shot.
#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "commands.hpp"
#include "fling/core/error.hpp"

extern char** environ;

namespace fling::cli {
namespace {

namespace fs = std::filesystem;

struct RenderArgs {
  std::string dir;
  std::string frames;
  std::string out = "render.png";
  bool convergence = false;
  int width = 1600;
  int height = 1000;
  std::string chromium;
  double timeout = 120;  // s: SwiftShader draws a few frames per second; the page needs one
};

// --chromium, else $FLING_CHROMIUM, else the first of Debian's and others' names on PATH.
std::string find_chromium(const std::string& given) {
  if (!given.empty()) return given;
  if (const char* env = std::getenv("FLING_CHROMIUM"); env && *env) return env;
  const char* path = std::getenv("PATH");
  std::stringstream dirs(path ? path : "/usr/bin:/bin");
  std::string dir;
  while (std::getline(dirs, dir, ':'))
    for (const char* name : {"chromium", "chromium-browser", "google-chrome", "chrome"}) {
      const fs::path p = fs::path(dir.empty() ? "." : dir) / name;
      if (access(p.c_str(), X_OK) == 0) return p.string();
    }
  return {};
}

// The last step of the result (states.csv: a header and one row per state), or −1 when unknown.
int last_step(const std::string& dir) {
  std::ifstream csv(fs::path(dir) / "states.csv");
  if (!csv) return -1;
  std::string line;
  int rows = 0;
  while (std::getline(csv, line)) rows += !line.empty();
  return rows - 2;
}

std::vector<int> parse_frames(const RenderArgs& args) {
  std::vector<int> frames;
  std::stringstream in(args.frames);
  std::string item;
  const int last = last_step(args.dir);
  while (std::getline(in, item, ',')) {
    char* end = nullptr;
    const long k = std::strtol(item.c_str(), &end, 10);
    FLING_CHECK(!item.empty() && end && *end == '\0' && k >= 0, args.dir, "--frames", args.frames,
                "expected steps as non-negative integers separated by commas, e.g. 0,10,20");
    FLING_CHECK(last < 0 || k <= last, args.dir, "--frames", args.frames, "step ", k, " is past the last step (", last, ")");
    frames.push_back(static_cast<int>(k));
  }
  return frames;
}

// Runs argv[0] with stdout and stderr into `log`; kills it after `timeout` s. Returns its exit status.
int run_with_timeout(const std::vector<std::string>& argv, const std::string& log, double timeout, bool& timed_out) {
  std::vector<char*> c_argv;
  for (const std::string& a : argv) c_argv.push_back(const_cast<char*>(a.c_str()));
  c_argv.push_back(nullptr);
  posix_spawn_file_actions_t actions;
  posix_spawn_file_actions_init(&actions);
  posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
  posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
  pid_t pid = 0;
  const int rc = posix_spawn(&pid, c_argv[0], &actions, nullptr, c_argv.data(), environ);
  posix_spawn_file_actions_destroy(&actions);
  FLING_CHECK(rc == 0, argv[0], "", "", "cannot start Chromium (", std::strerror(rc), ")");
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout);
  int status = 0;
  timed_out = false;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > deadline) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      timed_out = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return status;
}

std::string tail_of(const std::string& path, size_t bytes) {
  std::ifstream f(path);
  const std::string text((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  return text.size() > bytes ? "…" + text.substr(text.size() - bytes) : text;
}

bool is_png(const fs::path& path) {
  std::ifstream f(path, std::ios::binary);
  char magic[8] = {};
  f.read(magic, 8);
  return f && std::memcmp(magic, "\x89PNG\r\n\x1a\n", 8) == 0;
}

void run_render(const RenderArgs& args) {
  const fs::path page = fs::absolute(fs::path(args.dir) / "index.html");
  FLING_CHECK(fs::exists(page), page.string(), "", "",
              "no viewer page: run `fling solve` or `fling simulate` with --out ", args.dir, " first");
  FLING_CHECK(!args.convergence || fs::exists(fs::path(args.dir) / "convergence.csv"), args.dir, "--convergence", "",
              "no convergence log in this folder: only `fling solve` writes one");
  const std::vector<int> frames = parse_frames(args);
  FLING_CHECK(args.width > 0 && args.height > 0, args.dir, "--size", std::to_string(args.width) + "x" + std::to_string(args.height),
              "must be positive");
  const std::string chromium = find_chromium(args.chromium);
  FLING_CHECK(!chromium.empty() && access(chromium.c_str(), X_OK) == 0, chromium.empty() ? "chromium" : chromium, "", "",
              "Chromium not found: `fling render` takes its pictures with headless Chromium. Install it "
              "(Debian: apt-get install chromium, or bash scripts/install-deps.sh), or name it with --chromium PATH "
              "or FLING_CHROMIUM");

  std::string hash = "#render";
  if (args.convergence) {
    hash += "&view=convergence";
  } else if (!frames.empty()) {
    hash += "&overlay=";
    for (size_t i = 0; i < frames.size(); ++i) hash += (i ? "," : "") + std::to_string(frames[i]);
  }
  const fs::path out = fs::absolute(args.out);
  if (out.has_parent_path()) fs::create_directories(out.parent_path());
  fs::remove(out);
  char profile_template[] = "/tmp/fling-render-XXXXXX";
  FLING_CHECK(mkdtemp(profile_template) != nullptr, "/tmp", "", "", "cannot create a Chromium profile folder");
  const std::string profile = profile_template;
  const std::string log = profile + ".log";
  // The flags this machine needs (closed network, no GPU, root): no sandbox, no background connections, a
  // fresh profile; SwiftShader for WebGL, opted into explicitly (Chromium's automatic fallback is deprecated).
  const std::vector<std::string> argv = {
      chromium, "--headless", "--no-sandbox", "--disable-gpu", "--enable-unsafe-swiftshader",
      "--disable-background-networking", "--disable-component-update", "--disable-sync", "--no-first-run",
      "--disable-quic", "--hide-scrollbars", "--user-data-dir=" + profile,
      "--window-size=" + std::to_string(args.width) + "," + std::to_string(args.height),
      "--screenshot=" + out.string(), "file://" + page.string() + hash};
  bool timed_out = false;
  const int status = run_with_timeout(argv, log, args.timeout, timed_out);
  const std::string chromium_log = tail_of(log, 1500);
  std::error_code ec;
  fs::remove_all(profile, ec);
  fs::remove(log, ec);
  FLING_CHECK(!timed_out, chromium, "", "", "did not finish within ", args.timeout, " s; its last output:\n", chromium_log);
  FLING_CHECK(WIFEXITED(status) && WEXITSTATUS(status) == 0 && is_png(out), chromium, "", "",
              "did not write the picture ", out.string(), "; its last output:\n", chromium_log);
  std::printf("%s: %s of %s\n", out.string().c_str(),
              args.convergence ? "convergence plot" : (frames.empty() ? "first frame" : "steps " + args.frames).c_str(),
              page.string().c_str());
}

}  // namespace

void add_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand("render", "A PNG of a result folder's viewer page (headless Chromium)");
  cmd->add_option("dir", args->dir, "result folder of `fling solve` or `fling simulate` (with index.html)")->required();
  cmd->add_option("--frames", args->frames, "steps to overlay, e.g. 0,10,20 (the last drawn solid, earlier ones fainter)");
  cmd->add_option("--out,-o", args->out, "PNG file to write")->capture_default_str();
  cmd->add_flag("--convergence", args->convergence, "the convergence plot instead (objective per iteration, log scale)");
  cmd->add_option("--width", args->width, "picture width, px")->capture_default_str();
  cmd->add_option("--height", args->height, "picture height, px")->capture_default_str();
  cmd->add_option("--chromium", args->chromium, "Chromium to use (default: $FLING_CHROMIUM, else chromium on PATH)");
  cmd->add_option("--timeout", args->timeout, "give up after this many seconds")->capture_default_str();
  cmd->callback([args] { run_render(*args); });
}

}  // namespace fling::cli
