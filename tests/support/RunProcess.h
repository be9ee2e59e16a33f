#pragma once
// Runs a program as a user would, from a shell, and captures its exit status, stdout and stderr
// (stdin is /dev/null). Used by every test that checks a command-line contract.
#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <string>
#include <utility>
#include <vector>

#include "TempDir.h"

namespace isolab::test {

struct ProcessRun {
    int status = -1;  ///< exit status, or 128 + signal
    std::string out, err;
};

inline std::string shellQuote(const std::string& s) {
    std::string q(1, '\'');
    for (char c : s) {
        if (c == '\'') q.append("'\\''");
        else q.push_back(c);
    }
    q.push_back('\'');
    return q;
}

/// Runs `program args...` with extra environment variables; status -1 if it could not start.
inline ProcessRun runProcess(const std::string& program, const std::vector<std::string>& args,
                             const std::vector<std::pair<std::string, std::string>>& environment = {}) {
    static TempDir scratch;
    static int counter = 0;
    const auto errFile = scratch / ("stderr-" + std::to_string(counter++));
    std::string cmd;
    if (!environment.empty()) {
        cmd = "env";
        for (const auto& [name, value] : environment) cmd.append(" ").append(name).append("=").append(shellQuote(value));
        cmd.append(" ");
    }
    cmd.append(shellQuote(program));
    for (const auto& a : args) cmd.append(" ").append(shellQuote(a));
    cmd.append(" 2>").append(shellQuote(errFile.string())).append(" </dev/null");
    ProcessRun r;
    FILE* pipe = popen(cmd.c_str(), "r");
    if (!pipe) return r;
    std::array<char, 4096> buffer{};
    std::size_t n;
    while ((n = fread(buffer.data(), 1, buffer.size(), pipe)) > 0) r.out.append(buffer.data(), n);
    const int status = pclose(pipe);
    r.status = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::ifstream e(errFile);
    r.err.assign(std::istreambuf_iterator<char>(e), {});
    return r;
}

}  // namespace isolab::test
