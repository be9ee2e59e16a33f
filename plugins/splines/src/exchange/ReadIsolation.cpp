#include "ReadIsolation.h"

#include <cerrno>
#include <chrono>
#include <csignal>
#include <cstring>
#include <type_traits>

#include <fcntl.h>
#include <poll.h>
#include <sys/wait.h>
#include <unistd.h>

namespace isolab::splines::detail {

namespace {

// --- The wire format: tagged records, 'P' phase (1 byte) and 'R' result (u64 length + body) -----

class Writer {
public:
    template <class T>
    void pod(const T& value) {
        static_assert(std::is_trivially_copyable_v<T>);
        m_bytes.append(reinterpret_cast<const char*>(&value), sizeof value);
    }
    void text(const std::string& s) {
        pod<std::uint64_t>(s.size());
        m_bytes += s;
    }
    template <class T>
    void array(const std::vector<T>& v) {
        pod<std::uint64_t>(v.size());
        if (!v.empty()) m_bytes.append(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
    }
    std::string take() && { return std::move(m_bytes); }

private:
    std::string m_bytes;
};

class Reader {
public:
    explicit Reader(std::string_view bytes) : m_bytes(bytes) {}
    template <class T>
    bool pod(T& value) {
        if (m_bytes.size() < sizeof value) return false;
        std::memcpy(&value, m_bytes.data(), sizeof value);
        m_bytes.remove_prefix(sizeof value);
        return true;
    }
    bool text(std::string& s) {
        std::uint64_t n = 0;
        if (!pod(n) || n > m_bytes.size()) return false;
        s.assign(m_bytes.substr(0, n));
        m_bytes.remove_prefix(n);
        return true;
    }
    template <class T>
    bool array(std::vector<T>& v) {
        std::uint64_t n = 0;
        if (!pod(n) || n > m_bytes.size() / sizeof(T)) return false;
        v.resize(n);
        if (n) std::memcpy(v.data(), m_bytes.data(), n * sizeof(T));
        m_bytes.remove_prefix(n * sizeof(T));
        return true;
    }
    bool bytes(std::uint64_t n, std::string_view& out) {
        if (n > m_bytes.size()) return false;
        out = m_bytes.substr(0, n);
        m_bytes.remove_prefix(n);
        return true;
    }
    bool done() const { return m_bytes.empty(); }

private:
    std::string_view m_bytes;
};

static_assert(std::is_trivially_copyable_v<geom::Point3> && sizeof(geom::Point3) == 3 * sizeof(double));

void put(Writer& w, const geom::NurbsCurve& c) {
    w.pod<std::int32_t>(c.degree);
    w.array(c.knots);
    w.array(c.points);
    w.array(c.weights);
}

void put(Writer& w, const geom::NurbsSurface& s) {
    w.pod<std::int32_t>(s.degreeU);
    w.pod<std::int32_t>(s.degreeV);
    w.pod<std::int32_t>(s.countU);
    w.pod<std::int32_t>(s.countV);
    w.array(s.knotsU);
    w.array(s.knotsV);
    w.array(s.points);
    w.array(s.weights);
}

bool get(Reader& r, geom::NurbsCurve& c) {
    std::int32_t degree = 0;
    if (!r.pod(degree) || !r.array(c.knots) || !r.array(c.points) || !r.array(c.weights)) return false;
    c.degree = degree;
    return true;
}

bool get(Reader& r, geom::NurbsSurface& s) {
    std::int32_t du = 0, dv = 0, cu = 0, cv = 0;
    if (!r.pod(du) || !r.pod(dv) || !r.pod(cu) || !r.pod(cv)) return false;
    s.degreeU = du;
    s.degreeV = dv;
    s.countU = cu;
    s.countV = cv;
    return r.array(s.knotsU) && r.array(s.knotsV) && r.array(s.points) && r.array(s.weights);
}

// --- The child's side and the parent's ------------------------------------------------------------

bool writeAll(int fd, std::string_view bytes) {
    while (!bytes.empty()) {
        const ssize_t n = ::write(fd, bytes.data(), bytes.size());
        if (n < 0 && errno == EINTR) continue;
        if (n <= 0) return false;
        bytes.remove_prefix(static_cast<std::size_t>(n));
    }
    return true;
}

[[noreturn]] void runChild(int fd, const ReadFunction& read) {
    // The parent's crash handlers (a test framework's, the application's crash reporter) must not
    // run in the child: a crash there is the parent's to report, from the child's exit status.
    for (int signal : {SIGSEGV, SIGBUS, SIGFPE, SIGILL, SIGABRT, SIGTRAP}) std::signal(signal, SIG_DFL);
    const auto mark = [fd](ReadPhase phase) {
        const char record[2] = {'P', static_cast<char>(phase)};
        writeAll(fd, {record, 2});
    };
    const std::string body = serialise(read(mark));
    Writer header;
    header.pod('R');
    header.pod<std::uint64_t>(body.size());
    const bool ok = writeAll(fd, std::move(header).take()) && writeAll(fd, body);
    // _exit: no static destructors or atexit handlers of the parent's copy (threads it does not have).
    ::_exit(ok ? 0 : 3);
}

/// Everything the child wrote until it closed the pipe, or until @p deadline (false then).
bool readUntilClosed(int fd, std::chrono::steady_clock::time_point deadline, std::string& out) {
    char buffer[1 << 16];
    for (;;) {
        const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now()).count();
        if (left <= 0) return false;
        pollfd p{fd, POLLIN, 0};
        const int ready = ::poll(&p, 1, static_cast<int>(std::min<long long>(left, 1000)));
        if (ready < 0 && errno == EINTR) continue;
        if (ready < 0) return true;  // treated as closed: the status decides
        if (ready == 0) continue;
        const ssize_t n = ::read(fd, buffer, sizeof buffer);
        if (n < 0 && (errno == EINTR || errno == EAGAIN)) continue;
        if (n <= 0) return true;
        out.append(buffer, static_cast<std::size_t>(n));
    }
}

/// Splits the child's stream into the last phase it entered and its result, if complete.
std::optional<ReadResult> parseStream(std::string_view stream, ReadPhase& phase) {
    Reader r(stream);
    while (!r.done()) {
        char tag = 0;
        if (!r.pod(tag)) return std::nullopt;
        if (tag == 'P') {
            std::uint8_t p = 0;
            if (!r.pod(p) || p > static_cast<std::uint8_t>(ReadPhase::Convert)) return std::nullopt;
            phase = static_cast<ReadPhase>(p);
        } else if (tag == 'R') {
            std::uint64_t n = 0;
            std::string_view body;
            if (!r.pod(n) || !r.bytes(n, body) || !r.done()) return std::nullopt;  // the result comes last
            return deserialise(body);
        } else {
            return std::nullopt;
        }
    }
    return std::nullopt;
}

std::string signalText(int signal) {
    const char* name = sigabbrev_np(signal);
    return "signal " + std::to_string(signal) + (name ? std::string(" (SIG") + name + ")" : std::string());
}

}  // namespace

const char* phaseText(ReadPhase phase) {
    switch (phase) {
        case ReadPhase::Start: return "starting";
        case ReadPhase::Parse: return "parsing the file";
        case ReadPhase::Transfer: return "transferring its entities to shapes";
        case ReadPhase::Convert: return "converting the shapes to NURBS";
    }
    return "in an unknown phase";
}

std::string serialise(const ReadResult& result) {
    Writer w;
    w.pod<std::uint8_t>(result.ok() ? 1 : 0);
    w.pod<std::uint64_t>(result.diagnostics().size());
    for (const Diagnostic& d : result.diagnostics()) {
        w.pod<std::uint8_t>(d.severity == Severity::Error ? 1 : 0);
        w.text(d.message);
        w.text(d.location);
    }
    if (result.ok()) {
        w.pod<std::uint64_t>(result->size());
        for (const SplineShape& s : *result) {
            w.text(s.name);
            w.pod<std::uint8_t>(s.isCurve() ? 0 : 1);
            if (s.isCurve()) put(w, s.curve());
            else put(w, s.surface());
        }
    }
    return std::move(w).take();
}

std::optional<ReadResult> deserialise(std::string_view bytes) {
    Reader r(bytes);
    std::uint8_t ok = 0;
    std::uint64_t count = 0;
    if (!r.pod(ok) || !r.pod(count) || count > bytes.size()) return std::nullopt;
    std::vector<Diagnostic> diagnostics(count);
    for (Diagnostic& d : diagnostics) {
        std::uint8_t error = 0;
        if (!r.pod(error) || !r.text(d.message) || !r.text(d.location)) return std::nullopt;
        d.severity = error ? Severity::Error : Severity::Warning;
    }
    if (!ok) return r.done() && !diagnostics.empty() ? std::optional(ReadResult::failure(std::move(diagnostics))) : std::nullopt;
    if (!r.pod(count) || count > bytes.size()) return std::nullopt;
    std::vector<SplineShape> shapes(count);
    for (SplineShape& s : shapes) {
        std::uint8_t kind = 0;
        if (!r.text(s.name) || !r.pod(kind) || kind > 1) return std::nullopt;
        if (kind == 0) {
            geom::NurbsCurve c;
            if (!get(r, c)) return std::nullopt;
            s.geometry = std::move(c);
        } else {
            geom::NurbsSurface surface;
            if (!get(r, surface)) return std::nullopt;
            s.geometry = std::move(surface);
        }
    }
    if (!r.done()) return std::nullopt;
    return ReadResult(std::move(shapes), std::move(diagnostics));
}

ReadResult readIsolated(const std::string& where, const std::string& reader, double timeoutSeconds, const ReadFunction& read) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) return ReadResult::failure("cannot start the reader process: " + std::string(std::strerror(errno)), where);
    const pid_t pid = ::fork();
    if (pid < 0) {
        const int error = errno;
        ::close(fds[0]);
        ::close(fds[1]);
        return ReadResult::failure("cannot start the reader process: " + std::string(std::strerror(error)), where);
    }
    if (pid == 0) {
        ::close(fds[0]);
        runChild(fds[1], read);
    }
    ::close(fds[1]);
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeoutSeconds);
    std::string stream;
    const bool closed = readUntilClosed(fds[0], std::chrono::time_point_cast<std::chrono::steady_clock::duration>(deadline), stream);
    ::close(fds[0]);
    if (!closed) ::kill(pid, SIGKILL);
    int status = 0;
    pid_t waited = 0;
    do waited = ::waitpid(pid, &status, 0);
    while (waited < 0 && errno == EINTR);

    ReadPhase phase = ReadPhase::Start;
    std::optional<ReadResult> result = parseStream(stream, phase);
    if (!closed)
        return ReadResult::failure(reader + " did not finish within " + std::to_string(static_cast<long long>(timeoutSeconds)) +
                                       " s (" + phaseText(phase) + ") and was stopped",
                                   where);
    // waitpid fails (ECHILD) where the application ignores SIGCHLD: the stream alone decides then.
    const bool exitedCleanly = waited < 0 || (WIFEXITED(status) && WEXITSTATUS(status) == 0);
    if (result && exitedCleanly) return std::move(*result);
    if (waited == pid && WIFSIGNALED(status))
        return ReadResult::failure(reader + " crashed while " + phaseText(phase) + " (" + signalText(WTERMSIG(status)) +
                                       "): the file is damaged or uses entities OCCT does not check",
                                   where);
    const int code = waited == pid && WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    return ReadResult::failure(reader + " failed while " + phaseText(phase) + " (the reader process ended with status " +
                                   std::to_string(code) + ")",
                               where);
}

}  // namespace isolab::splines::detail
