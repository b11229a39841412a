#include "tests/support/cli.h"

#include <fcntl.h>
#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <chrono>
#include <cstdio>
#include <thread>

#include <gtest/gtest.h>

extern char** environ;

namespace sgf::testing {

CliResult RunSgfusion(const std::string& args) {
    return RunShell(std::string(SGF_SGFUSION_EXE) + " " + args);
}

CliResult RunShell(const std::string& command_line) {
    const std::string command = command_line + " 2>&1";
    CliResult r;
    FILE* pipe = popen(command.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buf{};
    while (fgets(buf.data(), buf.size(), pipe)) r.out += buf.data();
    const int raw = pclose(pipe);
    r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return r;
}

pid_t SpawnSgfusion(const std::vector<std::string>& args, const std::string& stderr_path,
                    const std::vector<std::string>& extra_env) {
    std::vector<std::string> env_text;
    for (char** e = environ; *e; ++e) env_text.emplace_back(*e);
    env_text.insert(env_text.end(), extra_env.begin(), extra_env.end());
    std::vector<char*> env;
    for (std::string& s : env_text) env.push_back(s.data());
    env.push_back(nullptr);
    std::vector<std::string> argv_text = {SGF_SGFUSION_EXE};
    argv_text.insert(argv_text.end(), args.begin(), args.end());
    std::vector<char*> argv;
    for (std::string& s : argv_text) argv.push_back(s.data());
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, "/dev/null", O_WRONLY, 0);
    posix_spawn_file_actions_addopen(&actions, STDERR_FILENO, stderr_path.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    pid_t pid = -1;
    const int rc = posix_spawn(&pid, argv[0], &actions, nullptr, argv.data(), env.data());
    posix_spawn_file_actions_destroy(&actions);
    return rc == 0 ? pid : -1;
}

ProcessEnd WaitForExit(pid_t pid, double timeout_s) {
    const auto start = std::chrono::steady_clock::now();
    ProcessEnd end;
    int raw = 0;
    for (;;) {
        const pid_t r = waitpid(pid, &raw, WNOHANG);
        end.seconds =
            std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
        if (r == pid) break;
        if (end.seconds > timeout_s) {
            kill(pid, SIGKILL);
            waitpid(pid, &raw, 0);
            return end;
        }
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
    end.exited = WIFEXITED(raw);
    end.status = end.exited ? WEXITSTATUS(raw) : -1;
    end.signal = WIFSIGNALED(raw) ? WTERMSIG(raw) : 0;
    return end;
}

std::filesystem::path FreshTempDir(const std::string& prefix, const std::string& name) {
    const std::filesystem::path dir =
        std::filesystem::path(::testing::TempDir()) / ("sgf-" + prefix + "-" + name);
    std::filesystem::remove_all(dir);
    std::filesystem::create_directories(dir);
    return dir;
}

int CountLines(const std::string& text) {
    int n = 0;
    for (char c : text) n += c == '\n' ? 1 : 0;
    return n;
}

}  // namespace sgf::testing
