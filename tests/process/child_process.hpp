#pragma once
// dartcatch-sim as a child process of a test: its stdin and (merged) stdout/stderr on pipes, and
// the ports it prints in its banner (it binds ephemeral ports with --drive-port 0 --natnet-port 0).

#include <fcntl.h>
#include <gtest/gtest.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <string>
#include <vector>

namespace dartcatch::test {

/// dartcatch-sim's arguments for a test beside others: paced in real time, every port ephemeral
/// (the banner names them: read_ports), then `rest`.
inline std::vector<std::string> realtime_sim_args(const std::vector<std::string>& rest) {
  std::vector<std::string> a = {"--pace",        "realtime", "--drive-port",  "0",
                                "--engine-port", "0",        "--natnet-port", "0"};
  a.insert(a.end(), rest.begin(), rest.end());
  return a;
}

/// A child process with its stdin and (merged) stdout/stderr on pipes.
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int in[2], out[2];
    if (::pipe2(in, O_CLOEXEC) != 0 || ::pipe2(out, O_CLOEXEC) != 0) return;
    pid_ = ::fork();
    if (pid_ == 0) {
      ::dup2(in[0], STDIN_FILENO);
      ::dup2(out[1], STDOUT_FILENO);
      ::dup2(out[1], STDERR_FILENO);
      std::vector<char*> argv;
      argv.push_back(const_cast<char*>(DARTCATCH_SIM_EXE));
      for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      ::execv(DARTCATCH_SIM_EXE, argv.data());
      ::_exit(127);
    }
    ::close(in[0]);
    ::close(out[1]);
    stdin_ = in[1];
    stdout_ = out[0];
  }
  ~Child() {
    if (pid_ > 0 && !exited_) {
      ::kill(pid_, SIGKILL);
      ::waitpid(pid_, nullptr, 0);
    }
    if (stdin_ >= 0) ::close(stdin_);
    if (stdout_ >= 0) ::close(stdout_);
  }

  /// Reads output until `needle` appears or `timeout_s` passes; returns everything read.
  std::string read_until(const std::string& needle, double timeout_s) {
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    while (output_.find(needle) == std::string::npos && std::chrono::steady_clock::now() < end) {
      pollfd p{stdout_, POLLIN, 0};
      if (::poll(&p, 1, 20) <= 0) continue;
      char buf[4096];
      const ssize_t n = ::read(stdout_, buf, sizeof(buf));
      if (n <= 0) break;
      output_.append(buf, static_cast<std::size_t>(n));
    }
    return output_;
  }
  void write_line(const std::string& line) {
    const std::string s = line + "\n";
    ASSERT_EQ(::write(stdin_, s.data(), s.size()), static_cast<ssize_t>(s.size()));
  }
  /// Waits for the exit (after `signal`, if non-zero); returns the exit status or −1.
  int wait(int signal, double timeout_s) {
    if (signal != 0) ::kill(pid_, signal);
    const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
    int status = 0;
    while (std::chrono::steady_clock::now() < end) {
      if (::waitpid(pid_, &status, WNOHANG) == pid_) {
        exited_ = true;
        (void)read_until("\x01", 0.05);  // drain
        return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
      }
      ::usleep(5000);
    }
    return -1;
  }
  [[nodiscard]] bool started() const { return pid_ > 0; }

 private:
  pid_t pid_ = -1;
  int stdin_ = -1;
  int stdout_ = -1;
  bool exited_ = false;
  std::string output_;
};

/// The drive port of "drives on udp 127.0.0.1:PORT" (−1 if absent).
inline int port_from_banner(const std::string& out) {
  const std::string key = "drives on udp 127.0.0.1:";
  const std::size_t at = out.find(key);
  if (at == std::string::npos) return -1;
  return std::stoi(out.substr(at + key.size()));
}

/// The NatNet command port of "natnet on udp 127.0.0.1:PORT" (−1 if absent).
inline int natnet_port_from_banner(const std::string& out) {
  const std::string key = "natnet on udp 127.0.0.1:";
  const std::size_t at = out.find(key);
  if (at == std::string::npos) return -1;
  return std::stoi(out.substr(at + key.size()));
}

/// dartcatch-sim's ports from its banner (read until "(command)"; −1 where absent).
struct SimPorts {
  std::string banner;
  int drives = -1;
  int natnet = -1;
  [[nodiscard]] bool ok() const { return drives > 0 && natnet > 0; }
};
inline SimPorts read_ports(Child& sim, double timeout_s = 20.0) {
  SimPorts p;
  p.banner = sim.read_until("(command)", timeout_s);
  p.drives = port_from_banner(p.banner);
  p.natnet = natnet_port_from_banner(p.banner);
  return p;
}

}  // namespace dartcatch::test
