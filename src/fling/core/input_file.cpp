// SPDX-License-Identifier: MIT
#include "fling/core/input_file.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "fling/core/error.hpp"

namespace fling {
namespace {

const char* kind_of(mode_t mode) {
  if (S_ISDIR(mode)) return "a directory";
  if (S_ISCHR(mode)) return "a character device";
  if (S_ISBLK(mode)) return "a block device";
  if (S_ISFIFO(mode)) return "a FIFO (named pipe)";
  if (S_ISSOCK(mode)) return "a socket";
  return "a special file";
}

/// Closes the descriptor on every path out.
struct Descriptor {
  int fd;
  ~Descriptor() {
    if (fd >= 0) ::close(fd);
  }
};

}  // namespace

std::string read_input_file(const std::string& path, std::string_view what, std::size_t max_bytes) {
  const std::string name(what);
  // O_NONBLOCK: opening a FIFO for reading would otherwise wait for a writer; the type is checked next.
  Descriptor file{::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC)};
  if (file.fd < 0) {
    const int err = errno;
    if (err == ENOENT) throw InputError(path, "", "", "cannot open file: no such " + name);
    if (err == ELOOP)
      throw InputError(path, "", "", "cannot open file: too many levels of symbolic links (a symlink loop?)");
    throw InputError(path, "", "", "cannot open file (" + name + "): " + std::strerror(err));
  }
  struct stat st {};
  if (::fstat(file.fd, &st) != 0) throw InputError(path, "", "", "cannot read the " + name + ": " + std::strerror(errno));
  if (!S_ISREG(st.st_mode))
    throw InputError(path, "", "", "the " + name + " is " + kind_of(st.st_mode) + ", not a regular file");
  const auto size = static_cast<unsigned long long>(st.st_size);
  if (size > max_bytes)
    throw InputError(path, "", detail::concat(size, " bytes"),
                     detail::concat("the ", name, " is larger than the ", max_bytes, " bytes fling accepts"));
  // The descriptor stays non-blocking; for a regular file that changes nothing.
  std::string text(static_cast<std::size_t>(size), '\0');
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t got = ::read(file.fd, text.data() + done, text.size() - done);
    if (got < 0 && errno == EINTR) continue;
    if (got < 0) throw InputError(path, "", "", "cannot read the " + name + ": " + std::strerror(errno));
    if (got == 0) break;  // shrank while being read
    done += static_cast<std::size_t>(got);
  }
  text.resize(done);
  // A file that grew meanwhile is read up to its size at open (and never past max_bytes).
  return text;
}

std::string input_file_problem(const std::string& path) {
  struct stat st {};
  if (::stat(path.c_str(), &st) != 0) {
    if (errno == ENOENT) return "not found";
    if (errno == ELOOP) return "is in a symlink loop (too many levels of symbolic links)";
    return std::string("cannot be read: ") + std::strerror(errno);
  }
  if (!S_ISREG(st.st_mode)) return std::string("is ") + kind_of(st.st_mode) + ", not a regular file";
  return "";
}

bool is_regular_input_file(const std::string& path) {
  struct stat st {};
  return ::stat(path.c_str(), &st) == 0 && S_ISREG(st.st_mode);
}

}  // namespace fling
