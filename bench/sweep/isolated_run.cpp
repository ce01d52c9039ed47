// SPDX-License-Identifier: MIT
#include "isolated_run.hpp"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstring>
#include <new>
#include <stdexcept>

namespace fling {
namespace {

void write_all(int fd, const std::string& s) {
  for (size_t done = 0; done < s.size();) {
    const ssize_t n = write(fd, s.data() + done, s.size() - done);
    if (n <= 0) _exit(5);  // the parent is gone
    done += static_cast<size_t>(n);
  }
}

[[noreturn]] void child(int fd, double memory_limit_gb,
                        const std::function<void(const std::function<void(const std::string&)>&)>& work) {
  if (memory_limit_gb > 0) {
    const auto bytes = static_cast<rlim_t>(memory_limit_gb * 1024.0 * 1024.0 * 1024.0);
    rlimit limit{bytes, bytes};
    setrlimit(RLIMIT_AS, &limit);
  }
  const auto send = [fd](const std::string& line) { write_all(fd, line + "\n"); };
  int code = 0;
  try {
    work(send);
  } catch (const std::bad_alloc&) {
    send("!out_of_memory");
    code = 3;
  } catch (const std::exception& e) {
    std::string what = e.what();
    for (char& c : what) if (c == '\n' || c == ',') c = ' ';
    send("!error: " + what);
    code = 4;
  }
  _exit(code);  // no static destructors or atexit handlers of the parent's copy
}

}  // namespace

IsolatedOutcome run_isolated(double budget_seconds, double memory_limit_gb,
                             const std::function<void(const std::function<void(const std::string&)>& send)>& work,
                             const std::function<void(const std::string&)>& on_line) {
  int fds[2];
  if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
  const pid_t pid = fork();
  if (pid < 0) throw std::runtime_error("fork failed");
  if (pid == 0) {
    close(fds[0]);
    child(fds[1], memory_limit_gb, work);
  }
  close(fds[1]);

  IsolatedOutcome out{"finished"};
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(budget_seconds);
  std::string pending;
  bool timed_out = false;
  char buf[4096];
  for (;;) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      kill(pid, SIGKILL);
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = poll(&p, 1, static_cast<int>(std::min<long long>(left.count(), 1000)));
    if (ready <= 0) continue;
    const ssize_t n = read(fds[0], buf, sizeof buf);
    if (n <= 0) break;  // EOF: the child exited
    pending.append(buf, static_cast<size_t>(n));
    for (size_t nl; (nl = pending.find('\n')) != std::string::npos; pending.erase(0, nl + 1)) {
      const std::string line = pending.substr(0, nl);
      if (!line.empty() && line[0] == '!') out.status = line.substr(1);
      else on_line(line);
    }
  }
  close(fds[0]);

  int wstatus = 0;
  rusage usage{};
  wait4(pid, &wstatus, 0, &usage);
  out.child_cpu = static_cast<double>(usage.ru_utime.tv_sec + usage.ru_stime.tv_sec) +
                  1e-6 * static_cast<double>(usage.ru_utime.tv_usec + usage.ru_stime.tv_usec);
  out.max_rss_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;
  if (timed_out) {
    out.status = "time_budget";
  } else if (WIFSIGNALED(wstatus)) {
    // SIGKILL from the kernel's OOM killer, SIGABRT from an uncaught failure to allocate in a thread, …
    out.status = std::string("crashed: ") + strsignal(WTERMSIG(wstatus));
  } else if (out.status == "finished" && WEXITSTATUS(wstatus) != 0) {
    out.status = "error: exit code " + std::to_string(WEXITSTATUS(wstatus));
  }
  return out;
}

}  // namespace fling
