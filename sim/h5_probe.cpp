// vdem — reading an input HDF5 file in a child process first: HDF5 does not check every
// structure it reads, and a damaged or hostile file can crash it, make it loop or make it
// allocate gigabytes. The child has bounded memory and time; only a file it read through is read
// by the caller.
#include <fcntl.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <csignal>
#include <cstring>
#include <exception>
#include <fstream>
#include <new>
#include <string>

#include "sim/h5_detail.hpp"
#include "sim/h5io.hpp"

namespace vdem::h5 {

namespace {

// The address space the process maps already (the child starts as its copy).
double mapped_bytes() {
  std::ifstream statm("/proc/self/statm");
  double pages = 0;
  statm >> pages;
  return pages * double(::sysconf(_SC_PAGESIZE));
}

[[noreturn]] void child(int out, const std::function<void()>& read, double file_bytes) {
  // Memory: what a valid file needs is a few times its size (every dataset's declared shape is
  // checked against the stored bytes before it is read) plus HDF5's caches; 1 GiB + 8 x the
  // file is far above that. The sanitizers map their own shadow memory and are left unbounded.
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__)
  const double as = mapped_bytes() + double(1 << 30) + 8 * file_bytes;
  const rlimit mem{rlim_t(as), rlim_t(as)};
  ::setrlimit(RLIMIT_AS, &mem);
#endif
  // Time: a valid packing reads in well under a second, any valid file at far more than 10 MB
  // per CPU second; ten seconds more for the rest. A read blocked without using the CPU (a FIFO
  // named as the file, or a loaded machine) ends at three times that.
  const auto seconds = rlim_t(10 + file_bytes / 1e7);
  const rlimit cpu{seconds, seconds + 5};
  ::setrlimit(RLIMIT_CPU, &cpu);
  ::alarm(unsigned(3 * seconds));
  // A stop signal ends the child (the caller's handler only sets a flag for its time loop).
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  // No core file, and no output: the caller prints the one line that says what happened.
  const rlimit core{0, 0};
  ::setrlimit(RLIMIT_CORE, &core);
  if (const int null = ::open("/dev/null", O_WRONLY); null >= 0) {
    ::dup2(null, STDOUT_FILENO);
    ::dup2(null, STDERR_FILENO);
  }
  std::string message;
  try {
    read();
    ::_exit(0);
  } catch (const std::bad_alloc&) {
    ::_exit(4);
  } catch (const std::exception& e) {
    message = e.what();
  } catch (...) {
    message = "an unknown exception";
  }
  for (std::size_t at = 0; at < message.size();) {
    const ssize_t k = ::write(out, message.data() + at, message.size() - at);
    if (k <= 0) break;
    at += std::size_t(k);
  }
  ::_exit(3);
}

}  // namespace

void probe_read(const std::string& path, const std::function<void()>& read) {
  struct stat st {};
  const double file_bytes = ::stat(path.c_str(), &st) == 0 ? double(st.st_size) : 0.0;
  int fds[2];
  if (::pipe(fds) != 0) throw Error("cannot read " + quote(path) + ": " + errno_text(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    const int e = errno;
    ::close(fds[0]), ::close(fds[1]);
    throw Error("cannot read " + quote(path) + ": " + errno_text(e));
  }
  if (pid == 0) {
    ::close(fds[0]);
    child(fds[1], read, file_bytes);
  }
  ::close(fds[1]);
  std::string message;
  char buf[4096];
  for (;;) {
    const ssize_t k = ::read(fds[0], buf, sizeof buf);
    if (k > 0) {
      message.append(buf, std::size_t(k));
    } else if (k == 0 || errno != EINTR) {
      break;
    }
  }
  ::close(fds[0]);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (WIFEXITED(status) && WEXITSTATUS(status) == 0) return;
  if (WIFEXITED(status) && WEXITSTATUS(status) == 3 && !message.empty()) {
    // The reader's own error (a refused value, a missing dataset): the same as the caller would
    // meet, or HDF5's failure once the memory bound was reached.
    throw Error(message);
  }
  std::string how;
  if (WIFSIGNALED(status)) {
    const int sig = WTERMSIG(status);
    how = sig == SIGXCPU || sig == SIGALRM
              ? "reading it took longer than any valid file of its size would"
              : "reading it crashed the HDF5 library (signal " + std::to_string(sig) + ", " +
                    std::string(::strsignal(sig)) + ")";
  } else if (WIFEXITED(status) && WEXITSTATUS(status) == 4) {
    how = "reading it needed more memory than any valid file of its size would";
  } else {
    how = "reading it failed (exit status " + std::to_string(WEXITSTATUS(status)) + ")";
  }
  throw Error("HDF5 file " + quote(path) + " is damaged: " + how +
              "; expected an intact file written by vdem (write it again or restore it)");
}

}  // namespace vdem::h5
