#include "Bvh.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <iterator>
#include <limits>
#include <unordered_map>
#include <unordered_set>

#include "isolab/geom/AtomicFile.h"

namespace isolab::animation {
namespace {

/// A whitespace-separated token and the 1-based line it starts on.
struct Token {
    std::string_view text;
    std::size_t line = 0;
};

/// A failure to report: message and line (0: no line).
struct ParseError {
    std::string message;
    std::size_t line = 0;
};

bool isSpace(char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n' || c == '\f' || c == '\v'; }

class Lexer {
public:
    explicit Lexer(std::string_view text) : m_text(text) {}

    /// The next token; an empty text at the end of the input.
    Token next() {
        while (m_pos < m_text.size() && isSpace(m_text[m_pos])) {
            if (m_text[m_pos] == '\n') ++m_line;
            ++m_pos;
        }
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && !isSpace(m_text[m_pos])) ++m_pos;
        return {m_text.substr(start, m_pos - start), m_line};
    }
    /// The rest of the current line (after the last token), consumed with its newline.
    std::string_view restOfLine() {
        const std::size_t start = m_pos;
        while (m_pos < m_text.size() && m_text[m_pos] != '\n') ++m_pos;
        const std::string_view rest = m_text.substr(start, m_pos - start);
        if (m_pos < m_text.size()) {
            ++m_pos;
            ++m_line;
        }
        return rest;
    }
    bool atEnd() const { return m_pos >= m_text.size(); }
    bool onlySpaceLeft() const {
        return std::all_of(m_text.begin() + static_cast<std::ptrdiff_t>(m_pos), m_text.end(), isSpace);
    }
    std::size_t line() const { return m_line; }
    std::size_t remainingBytes() const { return m_text.size() - m_pos; }

private:
    std::string_view m_text;
    std::size_t m_pos = 0;
    std::size_t m_line = 1;
};

std::string quote(std::string_view s) {
    constexpr std::size_t kMax = 40;
    std::string out = "'";
    for (char c : s.substr(0, kMax)) out += (static_cast<unsigned char>(c) < 0x20 || static_cast<unsigned char>(c) >= 0x7f) ? '?' : c;
    if (s.size() > kMax) out += "...";
    return out + "'";
}

/// A finite double, or an error naming the token. Accepts a leading '+' (from_chars does not).
bool parseDouble(std::string_view s, double& value, std::string& error) {
    std::string_view digits = s;
    if (!digits.empty() && digits.front() == '+') digits.remove_prefix(1);
    const auto [end, ec] = std::from_chars(digits.data(), digits.data() + digits.size(), value);
    if (digits.empty() || ec != std::errc() || end != digits.data() + digits.size()) {
        error = "not a number: " + quote(s);
        return false;
    }
    if (!std::isfinite(value)) {
        error = "non-finite value " + quote(s);
        return false;
    }
    return true;
}

bool parseCount(std::string_view s, std::size_t& value) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), value);
    return !s.empty() && ec == std::errc() && end == s.data() + s.size();
}

/// How one joint's channel values map onto a pose.
struct JointChannels {
    std::size_t first = 0;  ///< index of the joint's first value in a motion line
    bool root = false;
};

class Parser {
public:
    Parser(std::string_view text, const BvhReadOptions& options) : m_lex(text), m_options(options) {}

    bool run(Motion& motion, std::vector<Diagnostic>& warnings, ParseError& error) {
        if (!parseHierarchy(error)) return false;
        nameEndSites();
        for (auto& j : m_joints) motion.skeleton.addJoint(std::move(j));
        if (auto ok = motion.skeleton.checkHierarchy(); !ok) {  // a bug in the parser if it fires
            error = {ok.errorText(), m_lex.line()};
            return false;
        }
        return parseMotion(motion, warnings, error);
    }

private:
    bool fail(ParseError& error, std::string message, std::size_t line) {
        error = {std::move(message), line};
        return false;
    }
    bool expect(std::string_view keyword, ParseError& error, Token* got = nullptr) {
        const Token t = m_lex.next();
        if (got) *got = t;
        if (t.text.empty()) return fail(error, "truncated: expected " + std::string(keyword) + ", found the end of the file", t.line);
        if (t.text != keyword) return fail(error, "expected " + std::string(keyword) + ", found " + quote(t.text), t.line);
        return true;
    }
    bool number(double& value, ParseError& error, std::string_view what) {
        const Token t = m_lex.next();
        if (t.text.empty()) return fail(error, "truncated: expected " + std::string(what) + ", found the end of the file", t.line);
        std::string message;
        if (!parseDouble(t.text, value, message)) return fail(error, std::string(what) + ": " + message, t.line);
        return true;
    }

    bool newJoint(std::string_view name, int parent, bool endSite, std::size_t line, ParseError& error) {
        if (!endSite) {
            if (name.empty()) return fail(error, "truncated: expected a joint name, found the end of the file", line);
            if (name == "{" || name == "}") return fail(error, "missing joint name before " + quote(name), line);
            if (!m_names.insert(std::string(name)).second)
                return fail(error, "duplicate joint name " + quote(name) + " (joint names must be unique)", line);
        }
        Joint j;
        j.name = std::string(name);
        j.parent = parent;
        j.endSite = endSite;
        m_joints.push_back(std::move(j));
        m_open.push_back({m_joints.size() - 1, false, false});
        if (static_cast<int>(m_open.size()) > m_options.maxDepth)
            return fail(error, "hierarchy nested deeper than " + std::to_string(m_options.maxDepth) + " levels", line);
        Token brace;
        return expect("{", error, &brace);
    }

    bool parseChannels(Joint& joint, std::size_t line, ParseError& error) {
        const Token countToken = m_lex.next();
        std::size_t count = 0;
        if (countToken.text.empty()) return fail(error, "truncated: expected a CHANNELS count", countToken.line);
        if (!parseCount(countToken.text, count)) return fail(error, "CHANNELS count " + quote(countToken.text) + " is not a number", countToken.line);
        if (joint.endSite ? count != 0 : (count != 3 && count != 6))
            return fail(error, "CHANNELS " + std::to_string(count) + " for " + (joint.endSite ? std::string("an End Site: expected none") : quote(joint.name) + ": expected 3 or 6"), line);
        bool seen[6] = {};
        int rotations = 0;
        for (std::size_t k = 0; k < count; ++k) {
            const Token t = m_lex.next();
            if (t.text.empty()) return fail(error, "truncated: expected a channel name", t.line);
            const auto c = channelFromName(t.text);
            if (!c) return fail(error, "unknown channel " + quote(t.text) + " (expected Xposition, Yposition, Zposition, Xrotation, Yrotation or Zrotation)", t.line);
            if (seen[static_cast<int>(*c)]) return fail(error, "channel " + quote(t.text) + " listed twice for " + quote(joint.name), t.line);
            seen[static_cast<int>(*c)] = true;
            rotations += isRotation(*c) ? 1 : 0;
            joint.channels.push_back(*c);
        }
        if (count > 0 && rotations != 3)
            return fail(error, "CHANNELS of " + quote(joint.name) + " need Xrotation, Yrotation and Zrotation", line);
        m_channelCount += count;
        return true;
    }

    bool parseHierarchy(ParseError& error) {
        const Token first = m_lex.next();
        if (first.text.empty()) return fail(error, "empty file: expected HIERARCHY", first.line);
        if (first.text != "HIERARCHY") return fail(error, "expected HIERARCHY, found " + quote(first.text), first.line);
        Token rootToken = m_lex.next();
        if (rootToken.text.empty()) return fail(error, "empty hierarchy: expected ROOT, found the end of the file", rootToken.line);
        if (rootToken.text != "ROOT") return fail(error, "expected ROOT, found " + quote(rootToken.text), rootToken.line);
        const Token name = m_lex.next();
        if (!newJoint(name.text, -1, false, name.line, error)) return false;

        while (!m_open.empty()) {
            const Token t = m_lex.next();
            Open& open = m_open.back();
            Joint& current = m_joints[open.joint];
            if (t.text.empty()) return fail(error, "truncated: the hierarchy ends inside " + (current.endSite ? std::string("an End Site") : quote(current.name)), t.line);
            if (t.text == "OFFSET") {
                if (open.hasOffset) return fail(error, "second OFFSET in " + quote(current.name), t.line);
                for (int k = 0; k < 3; ++k)
                    if (!number(current.offset[k], error, "OFFSET")) return false;
                open.hasOffset = true;
            } else if (t.text == "CHANNELS") {
                if (open.hasChannels) return fail(error, "second CHANNELS in " + quote(current.name), t.line);
                if (!parseChannels(current, t.line, error)) return false;
                open.hasChannels = true;
            } else if (t.text == "JOINT") {
                if (current.endSite) return fail(error, "JOINT inside an End Site", t.line);
                const Token n = m_lex.next();
                if (!newJoint(n.text, static_cast<int>(open.joint), false, n.line, error)) return false;
            } else if (t.text == "End") {
                if (current.endSite) return fail(error, "End Site inside an End Site", t.line);
                if (!expect("Site", error)) return false;
                if (!newJoint("", static_cast<int>(open.joint), true, t.line, error)) return false;
            } else if (t.text == "}") {
                if (!open.hasOffset) return fail(error, "no OFFSET in " + (current.endSite ? std::string("End Site") : quote(current.name)), t.line);
                if (!open.hasChannels && !current.endSite) return fail(error, "no CHANNELS in " + quote(current.name), t.line);
                m_open.pop_back();
            } else if (t.text == "ROOT") {
                return fail(error, "ROOT inside a joint (unbalanced braces)", t.line);
            } else if (t.text == "MOTION") {
                return fail(error, "MOTION inside " + (current.endSite ? std::string("an End Site") : quote(current.name)) + ": a closing brace is missing", t.line);
            } else {
                return fail(error, "unexpected " + quote(t.text) + " in the hierarchy", t.line);
            }
        }
        return true;
    }

    /// "<parent>_End", with a suffix where that name is taken ("<parent>_End2", ...). The next
    /// suffix to try is kept per name, so many end sites under one joint stay linear.
    void nameEndSites() {
        std::unordered_map<std::string, int> nextSuffix;
        for (Joint& j : m_joints) {
            if (!j.endSite) continue;
            const std::string base = m_joints[static_cast<std::size_t>(j.parent)].name + "_End";
            int& k = nextSuffix[base];
            std::string name = k == 0 ? base : base + std::to_string(k + 1);
            while (m_names.count(name) != 0) name = base + std::to_string(++k + 1);
            ++k;
            m_names.insert(name);
            j.name = std::move(name);
        }
    }

    bool parseMotion(Motion& motion, std::vector<Diagnostic>& warnings, ParseError& error) {
        Token t = m_lex.next();
        if (t.text.empty()) return fail(error, "truncated: expected MOTION after the hierarchy", t.line);
        if (t.text == "ROOT") return fail(error, "a second ROOT: only one skeleton per file is supported", t.line);
        if (t.text != "MOTION") return fail(error, "expected MOTION, found " + quote(t.text), t.line);

        // "Frames: N" (also "Frames:N").
        t = m_lex.next();
        std::string_view framesText;
        if (t.text == "Frames:") {
            framesText = m_lex.next().text;
        } else if (t.text.starts_with("Frames:")) {
            framesText = t.text.substr(7);
        } else {
            return fail(error, t.text.empty() ? std::string("truncated: expected Frames:") : "expected Frames:, found " + quote(t.text), t.line);
        }
        std::size_t declared = 0;
        if (!parseCount(framesText, declared)) return fail(error, "Frames: " + quote(framesText) + " is not a non-negative integer", t.line);
        const std::size_t framesLine = t.line;

        t = m_lex.next();
        if (t.text != "Frame") return fail(error, t.text.empty() ? std::string("truncated: expected Frame Time:") : "expected Frame Time:, found " + quote(t.text), t.line);
        t = m_lex.next();
        std::string_view timeText;
        if (t.text == "Time:") {
            timeText = m_lex.next().text;
        } else if (t.text.starts_with("Time:")) {
            timeText = t.text.substr(5);
        } else {
            return fail(error, "expected Frame Time:, found " + quote(t.text), t.line);
        }
        std::string message;
        if (!parseDouble(timeText, motion.frameTimeSeconds, message)) return fail(error, "Frame Time: " + message, t.line);
        if (!(motion.frameTimeSeconds > 0)) return fail(error, "Frame Time must be positive, found " + quote(timeText), t.line);

        // The memory the frames will take, before any of it is allocated.
        const Skeleton& skeleton = motion.skeleton;
        const std::size_t n = skeleton.size();
        const bool movingOffsets = std::any_of(skeleton.joints().begin(), skeleton.joints().end(),
                                               [](const Joint& j) { return j.parent >= 0 && j.hasPositionChannels(); });
        const std::size_t frameBytes = sizeof(Pose) + n * sizeof(Quaternion) + (movingOffsets ? n * sizeof(geom::Vector3) : 0);
        const std::size_t maxFrames = m_options.maxFrameBytes / frameBytes;
        if (declared > maxFrames)
            return fail(error, "Frames: " + std::to_string(declared) + " of " + std::to_string(n) + " joints need " +
                                   std::to_string(static_cast<unsigned long long>(std::min(1e18, static_cast<double>(declared) * static_cast<double>(frameBytes) / (1 << 20)))) +
                                   " MiB, over the limit of " + std::to_string(m_options.maxFrameBytes >> 20) + " MiB",
                        framesLine);

        std::vector<JointChannels> layout(n);
        for (std::size_t i = 0, first = 0; i < n; ++i) {
            layout[i] = {first, skeleton.joints()[i].parent < 0};
            first += skeleton.joints()[i].channels.size();
        }

        // A line holds at least two bytes a value: never reserve more than the rest of the file holds.
        const std::size_t perLine = std::max<std::size_t>(1, 2 * m_channelCount);
        motion.frames.reserve(std::min(declared, m_lex.remainingBytes() / perLine + 1));
        const Pose rest = skeleton.restPose();
        std::vector<double> values;
        values.reserve(m_channelCount);
        {
            const Token extra = Lexer(m_lex.restOfLine()).next();
            if (!extra.text.empty()) return fail(error, "unexpected " + quote(extra.text) + " after Frame Time (motion lines start on the next line)", t.line);
        }
        while (!m_lex.atEnd()) {
            const std::size_t line = m_lex.line();
            const std::string_view text = m_lex.restOfLine();
            values.clear();
            Lexer fields(text);
            for (Token f = fields.next(); !f.text.empty(); f = fields.next()) {
                if (values.size() == m_channelCount) {
                    values.push_back(0);  // one too many: count it, stop reading
                    break;
                }
                double v = 0;
                if (!parseDouble(f.text, v, message)) {
                    if (f.text == "HIERARCHY" || f.text == "ROOT") return fail(error, "a second hierarchy after the motion data is not supported", line);
                    return fail(error, "motion frame " + std::to_string(motion.frames.size() + 1) + ": " + message, line);
                }
                values.push_back(v);
            }
            if (values.empty()) continue;  // blank line
            if (values.size() != m_channelCount) {
                const bool last = m_lex.onlySpaceLeft();
                if (last && values.size() < m_channelCount && motion.frames.size() < declared)
                    return fail(error, "truncated: motion frame " + std::to_string(motion.frames.size() + 1) + " has " + std::to_string(values.size()) + " of " +
                                           std::to_string(m_channelCount) + " values",
                                line);
                return fail(error, "motion frame " + std::to_string(motion.frames.size() + 1) + " has " + (values.size() > m_channelCount ? "more than " : "") +
                                       std::to_string(std::min(values.size(), m_channelCount)) + " values, expected " + std::to_string(m_channelCount) +
                                       " (one per channel)",
                            line);
            }
            if (motion.frames.size() >= maxFrames)
                return fail(error, "more than " + std::to_string(maxFrames) + " motion frames: over the memory limit of " +
                                       std::to_string(m_options.maxFrameBytes >> 20) + " MiB",
                            line);
            motion.frames.push_back(poseFromValues(skeleton, layout, values, rest, movingOffsets));
        }
        if (motion.frames.size() < declared)
            return fail(error, "truncated: Frames: declares " + std::to_string(declared) + " frames, the file holds " + std::to_string(motion.frames.size()),
                        m_lex.line());
        if (motion.frames.size() > declared)
            warnings.push_back({Severity::Warning,
                                "Frames: declares " + std::to_string(declared) + " frames, the file holds " + std::to_string(motion.frames.size()) +
                                    " complete motion lines: all " + std::to_string(motion.frames.size()) + " were read",
                                std::to_string(framesLine)});
        return true;
    }

    static Pose poseFromValues(const Skeleton& skeleton, const std::vector<JointChannels>& layout, const std::vector<double>& values, const Pose& rest,
                               bool movingOffsets) {
        Pose pose = rest;
        if (movingOffsets) {
            pose.offsets.resize(skeleton.size());
            for (std::size_t i = 0; i < skeleton.size(); ++i) pose.offsets[i] = skeleton.joints()[i].offset;
        }
        for (std::size_t i = 0; i < skeleton.size(); ++i) {
            const Joint& j = skeleton.joints()[i];
            Quaternion q;
            geom::Vector3& position = layout[i].root ? pose.rootTranslation : (movingOffsets ? pose.offsets[i] : pose.rootTranslation);
            for (std::size_t c = 0; c < j.channels.size(); ++c) {
                const double v = values[layout[i].first + c];
                const Channel ch = j.channels[c];
                if (isRotation(ch)) {
                    geom::Vector3 axis;
                    axis[channelAxis(ch)] = 1;
                    q = q * Quaternion::fromAxisAngle(axis, geom::radiansFromDegrees(v));
                } else {
                    position[channelAxis(ch)] = v;
                }
            }
            pose.rotations[i] = q.normalized();
        }
        return pose;
    }

    struct Open {
        std::size_t joint = 0;
        bool hasOffset = false;
        bool hasChannels = false;
    };

    Lexer m_lex;
    BvhReadOptions m_options;
    std::vector<Open> m_open;
    std::vector<Joint> m_joints;
    std::unordered_set<std::string> m_names;
    std::size_t m_channelCount = 0;
};

}  // namespace

Result<Motion> parseBvh(std::string_view text, const BvhReadOptions& options, std::string_view sourceName) {
    if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);  // a UTF-8 byte order mark
    Motion motion;
    std::vector<Diagnostic> warnings;
    ParseError error;
    Parser parser(text, options);
    const std::string name(sourceName);
    if (!parser.run(motion, warnings, error))
        return Result<Motion>::failure(error.message, error.line > 0 ? name + ":" + std::to_string(error.line) : name);
    for (auto& w : warnings) w.location = name + ":" + w.location;
    return Result<Motion>(std::move(motion), std::move(warnings));
}

Result<Motion> readBvh(const std::filesystem::path& path, const BvhReadOptions& options) {
    std::ifstream in(path, std::ios::binary);
    if (!in) return Result<Motion>::failure("cannot open the file", path.string());
    std::error_code ec;
    const auto size = std::filesystem::file_size(path, ec);
    if (ec) return Result<Motion>::failure("cannot read the file size: " + ec.message(), path.string());
    // Text is at least two bytes a value; a file larger than its frames' limit could be is refused.
    if (size > options.maxFrameBytes + (std::size_t{64} << 20))
        return Result<Motion>::failure("file of " + std::to_string(size >> 20) + " MiB is over the limit", path.string());
    std::string text(static_cast<std::size_t>(size), '\0');
    in.read(text.data(), static_cast<std::streamsize>(size));
    text.resize(static_cast<std::size_t>(in.gcount()));
    return parseBvh(text, options, path.string());
}

namespace {

void appendNumber(std::string& out, double v) {
    if (v == 0) v = 0;  // no "-0"
    char buffer[32];
    const auto [end, ec] = std::to_chars(buffer, buffer + sizeof buffer, v);  // shortest text that reads back exactly
    out.append(buffer, ec == std::errc() ? end : buffer);
}

/// The channels a joint is written with (see writeBvhText).
std::vector<Channel> writtenChannels(const Joint& j) {
    if (j.endSite) return {};
    std::vector<Channel> channels = j.channels;
    const auto rotations = std::count_if(channels.begin(), channels.end(), isRotation);
    if (rotations != 3) {
        std::erase_if(channels, isRotation);
        channels.insert(channels.end(), {Channel::Zrotation, Channel::Xrotation, Channel::Yrotation});
    }
    if (j.parent < 0 && !j.hasPositionChannels())
        channels.insert(channels.begin(), {Channel::Xposition, Channel::Yposition, Channel::Zposition});
    return channels;
}

bool isWritableName(const std::string& name) {
    return !name.empty() && std::none_of(name.begin(), name.end(), [](char c) { return isSpace(c) || c == '{' || c == '}'; });
}

}  // namespace

Result<std::string> writeBvhText(const Motion& motion) {
    using R = Result<std::string>;
    const Skeleton& skeleton = motion.skeleton;
    if (auto ok = skeleton.checkHierarchy(); !ok) return R::failure("cannot write BVH: " + ok.errorText());
    if (!(motion.frameTimeSeconds > 0) || !std::isfinite(motion.frameTimeSeconds)) return R::failure("cannot write BVH: frame time must be positive");
    const std::size_t n = skeleton.size();
    std::vector<std::vector<int>> kids(n);
    for (std::size_t i = 0; i < n; ++i)
        if (skeleton.joints()[i].parent >= 0) kids[static_cast<std::size_t>(skeleton.joints()[i].parent)].push_back(static_cast<int>(i));
    std::unordered_set<std::string_view> names;
    for (std::size_t i = 0; i < n; ++i) {
        const Joint& j = skeleton.joints()[i];
        if (j.endSite && (!kids[i].empty() || j.parent < 0)) return R::failure("cannot write BVH: end site '" + j.name + "' is the root or has children");
        if (!j.endSite && !names.insert(j.name).second) return R::failure("cannot write BVH: duplicate joint name '" + j.name + "'");
        if (!j.endSite && !isWritableName(j.name)) return R::failure("cannot write BVH: joint " + std::to_string(i) + " has no name, or one with spaces or braces");
    }

    std::string out = "HIERARCHY\n";
    std::vector<int> order;  // the depth-first order the motion lines follow
    // Explicit stack of (joint, next child to visit): deep skeletons do not recurse.
    std::vector<std::pair<int, std::size_t>> stack;
    const auto open = [&](int i) {
        const Joint& j = skeleton.joint(i);
        const std::string indent(2 * stack.size(), ' ');
        out += indent + (j.endSite ? std::string("End Site") : (j.parent < 0 ? "ROOT " : "JOINT ") + j.name) + "\n" + indent + "{\n";
        out += indent + "  OFFSET";
        for (int k = 0; k < 3; ++k) {
            out += ' ';
            appendNumber(out, j.offset[k]);
        }
        out += '\n';
        const auto channels = writtenChannels(j);
        if (!channels.empty()) {
            out += indent + "  CHANNELS " + std::to_string(channels.size());
            for (Channel c : channels) out += " " + std::string(channelName(c));
            out += '\n';
        }
        order.push_back(i);
        stack.emplace_back(i, 0);
    };
    open(skeleton.root());
    while (!stack.empty()) {
        auto& [joint, next] = stack.back();
        const auto& children = kids[static_cast<std::size_t>(joint)];
        if (next < children.size()) {
            open(children[next++]);
        } else {
            stack.pop_back();
            out += std::string(2 * stack.size(), ' ') + "}\n";
        }
    }

    out += "MOTION\nFrames: " + std::to_string(motion.frames.size()) + "\nFrame Time: ";
    appendNumber(out, motion.frameTimeSeconds);
    out += '\n';
    for (std::size_t f = 0; f < motion.frames.size(); ++f) {
        const Pose& pose = motion.frames[f];
        if (pose.rotations.size() != n || (!pose.offsets.empty() && pose.offsets.size() != n))
            return R::failure("cannot write BVH: frame " + std::to_string(f) + " does not match the skeleton's " + std::to_string(n) + " joints");
        bool first = true;
        for (int i : order) {
            const Joint& j = skeleton.joint(i);
            const auto channels = writtenChannels(j);
            if (channels.empty()) continue;
            const auto k = static_cast<std::size_t>(i);
            const EulerOrder eulerOrder = Joint{"", j.parent, {}, channels, false}.rotationOrder();
            const auto angles = eulerFromQuaternion(pose.rotations[k], eulerOrder);
            const geom::Vector3& position = j.parent < 0 ? pose.rootTranslation : (pose.offsets.empty() ? j.offset : pose.offsets[k]);
            std::size_t rotation = 0;
            for (Channel c : channels) {
                if (!first) out += ' ';
                first = false;
                const double v = isRotation(c) ? geom::degreesFromRadians(angles[rotation++]) : position[channelAxis(c)];
                if (!std::isfinite(v)) return R::failure("cannot write BVH: frame " + std::to_string(f) + " has a non-finite value for '" + j.name + "'");
                appendNumber(out, v);
            }
        }
        out += '\n';
    }
    return out;
}

Status writeBvh(const Motion& motion, const std::filesystem::path& path) {
    const auto text = writeBvhText(motion);
    if (!text) return Status::failure(text.errorText(), path.string());
    AtomicFile file(path);
    if (auto ok = file.open(); !ok) return ok;
    file.write(text->data(), text->size());
    return file.commit();
}

std::size_t frameIndexAt(const Motion& motion, double tSeconds) {
    if (motion.frames.empty() || !std::isfinite(tSeconds) || tSeconds <= 0) return 0;
    const double u = std::floor(tSeconds / motion.frameTimeSeconds + 1e-9);  // a time on a frame picks that frame
    const double last = static_cast<double>(motion.frames.size() - 1);
    return static_cast<std::size_t>(std::min(u, last));
}

Pose poseAt(const Motion& motion, double tSeconds) {
    if (motion.frames.empty()) return motion.skeleton.restPose();
    const std::size_t i = frameIndexAt(motion, tSeconds);
    if (i + 1 >= motion.frames.size() || !std::isfinite(tSeconds)) return motion.frames[i];
    const double s = std::clamp(tSeconds / motion.frameTimeSeconds - static_cast<double>(i), 0.0, 1.0);
    const Pose& a = motion.frames[i];
    const Pose& b = motion.frames[i + 1];
    Pose pose = a;
    pose.rootTranslation = a.rootTranslation + (b.rootTranslation - a.rootTranslation) * s;
    for (std::size_t k = 0; k < pose.rotations.size() && k < b.rotations.size(); ++k) pose.rotations[k] = slerp(a.rotations[k], b.rotations[k], s);
    for (std::size_t k = 0; k < pose.offsets.size() && k < b.offsets.size(); ++k) pose.offsets[k] = a.offsets[k] + (b.offsets[k] - a.offsets[k]) * s;
    return pose;
}

}  // namespace isolab::animation
