// ParameterSpec -> CLI11 options -> text -> parseParameterValue -> validateParameters, and the
// --help text of the same table.
#include "CommandLine.h"

#include <algorithm>
#include <cctype>
#include <iostream>
#include <sstream>

namespace isolab::cli {

using namespace isolab::plugin;

void fail(const std::string& message) { std::cerr << "isolab-cli: " << message << "\n"; }

int usageError(const std::string& message, const std::string& usage) {
    fail(message);
    std::cerr << "run 'isolab-cli " << usage << " --help' for usage\n";
    return ExitUsage;
}

bool looksLikeOption(const std::string& word) {
    if (word.size() < 2 || word[0] != '-') return false;
    const char c = word[1] == '-' ? (word.size() > 2 ? word[2] : '\0') : word[1];
    return !(std::isdigit(static_cast<unsigned char>(c)) || c == '.');
}

namespace {

std::string valueName(const ParameterSpec& spec) {
    switch (spec.type) {
        case ParameterType::Bool: return "";
        case ParameterType::Int: return "N";
        case ParameterType::Double: return "X";
        case ParameterType::String: return "TEXT";
        case ParameterType::Enum: {
            std::string s;
            for (const auto& c : spec.choices) s += (s.empty() ? "" : "|") + c;
            return s;
        }
        case ParameterType::Path: return spec.pathRole == PathRole::Folder ? "DIR" : "PATH";
        case ParameterType::Vector3: return "X,Y,Z";
        case ParameterType::DoubleList: return "X,...";
        case ParameterType::NodeRef: return "NODE";
    }
    return "VALUE";
}

std::string optionHelp(const ParameterSpec& spec) {
    std::string help = spec.help;
    auto add = [&](const std::string& s) {
        if (!s.empty()) help += (help.empty() ? "" : "; ") + s;
    };
    if (spec.type != ParameterType::Enum) add(describeConstraints(spec));
    if (!spec.units.empty()) add("in " + spec.units);
    if (spec.defaultValue && spec.type != ParameterType::Bool) add("default " + formatValue(*spec.defaultValue));
    return help;
}

bool onByDefault(const ParameterSpec& spec) {
    return spec.type == ParameterType::Bool && spec.defaultValue && std::get<bool>(*spec.defaultValue);
}

std::string upper(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    return s;
}

}  // namespace

AlgorithmCommand::AlgorithmCommand(CLI::App& parent, const Algorithm& algorithm, const std::string& owner, bool asRun)
    : m_algorithm(algorithm), m_info(algorithm.info()), m_owner(owner) {
    if (asRun) m_info.positionals.clear();  // `run ID`: every parameter an option
    m_usage = asRun ? "run " + m_info.id : m_info.verb;
    m_app = parent.add_subcommand(asRun ? m_info.id : m_info.verb, m_info.summary);
    // Words CLI11 does not take are ours to report (unrecognised()), in our own words.
    m_app->allow_extras();
    m_app->set_help_flag();
    m_help = m_app->add_flag("-h,--help");
    const std::vector<ParameterSpec> parameters = algorithm.parameters();
    for (const auto& name : m_info.positionals) {
        const ParameterSpec* spec = findParameter(parameters, name);
        ISOLAB_CHECK(spec != nullptr);  // the registry checked it
        m_bound.push_back({*spec, m_app->add_option(upper(name)), false, true});
    }
    for (const auto& spec : parameters) {
        if (std::find(m_info.positionals.begin(), m_info.positionals.end(), spec.name) != m_info.positionals.end()) continue;
        Bound bound{spec};
        std::string names = "--" + spec.name;
        if (spec.type == ParameterType::Bool) {
            bound.negated = onByDefault(spec);
            if (bound.negated) names = "--no-" + spec.name;
            else if (spec.shortName) names = std::string("-") + spec.shortName + "," + names;
            bound.option = m_app->add_flag(names);
        } else {
            if (spec.shortName) names = std::string("-") + spec.shortName + "," + names;
            // Exactly one word after the option, whatever it looks like: "--level -500" is a value.
            bound.option = m_app->add_option(names)->type_name(valueName(spec));
        }
        bound.option->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
        m_bound.push_back(std::move(bound));
    }
    m_scene = m_app->add_option("--scene")->multi_option_policy(CLI::MultiOptionPolicy::TakeLast);
}

std::optional<std::string> AlgorithmCommand::unrecognised() const {
    const auto extras = m_app->remaining();
    if (extras.empty()) return std::nullopt;
    const std::string& word = extras.front();
    if (looksLikeOption(word)) return "unknown option '" + word.substr(0, word.find('=')) + "' for '" + m_usage + "'";
    return "unexpected argument '" + word + "'";
}

Result<ParameterValues> AlgorithmCommand::values() const {
    ParameterValues given;
    std::vector<Diagnostic> problems;
    for (const auto& b : m_bound) {
        if (b.option->count() == 0) continue;
        std::string text = b.option->results().back();
        if (b.spec.type == ParameterType::Bool) {
            // A flag is "1"; CLI11 keeps the value of --flag=VALUE, "-1" for a false one.
            if (text == "-1") text = "false";
            auto on = parseParameterValue(b.spec, text);
            if (!on) problems.insert(problems.end(), on.diagnostics().begin(), on.diagnostics().end());
            else given.set(b.spec.name, std::get<bool>(*on) != b.negated);
            continue;
        }
        auto value = parseParameterValue(b.spec, text);
        if (!value) problems.insert(problems.end(), value.diagnostics().begin(), value.diagnostics().end());
        else given.set(b.spec.name, std::move(*value));
    }
    if (!problems.empty()) return Result<ParameterValues>::failure(std::move(problems));
    return validateParameters(m_algorithm.parameters(), given, m_info.id);
}

std::optional<std::string> AlgorithmCommand::scenePath() const {
    if (m_scene->count() == 0) return std::nullopt;
    return m_scene->results().back();
}

std::string AlgorithmCommand::summary() const {
    const std::string where = m_owner == "core" ? "built-in" : "plugin " + m_owner;
    return m_info.summary + " [" + where + ": " + m_info.id + "]";
}

std::string AlgorithmCommand::help() const {
    struct Line {
        std::string left, help, usage;
        bool required;
    };
    std::vector<Line> lines;
    for (const auto& b : m_bound) {
        if (b.positional) continue;
        const ParameterSpec& p = b.spec;
        const std::string name = "--" + std::string(b.negated ? "no-" : "") + p.name;
        const std::string value = p.type == ParameterType::Bool ? "" : " " + valueName(p);
        std::string left = "  ";
        if (p.shortName && !b.negated) left += std::string("-") + p.shortName + ", ";
        std::string help = p.type == ParameterType::Bool ? p.help + (b.negated ? " (turns it off)" : "") : optionHelp(p);
        lines.push_back({left + name + value, help, name + value, p.required()});
    }
    lines.push_back({"  --scene SCENE.json", "the document: node references resolve in it, and a change the algorithm makes is saved to it",
                     "--scene SCENE.json", false});
    std::ostringstream s;
    s << "usage: isolab-cli " << m_usage;
    for (const auto& p : m_info.positionals) s << " " << upper(p);
    for (const auto& l : lines) s << " " << (l.required ? l.usage : "[" + l.usage + "]");
    s << "\n\n" << summary() << "\n\noptions:\n";
    for (auto l : lines) {
        if (l.left.size() < 28) l.left.resize(28, ' ');
        else l.left += "  ";
        s << l.left << l.help << "\n";
    }
    s << "\n";
    if (!m_info.positionals.empty()) {
        s << "Arguments:\n";
        for (const auto& b : m_bound)
            if (b.positional) s << "  " << upper(b.spec.name) << ": " << optionHelp(b.spec) << "\n";
        s << "\n";
    }
    s << m_info.details << (m_info.details.empty() ? "" : "\n") << "Prints the run's report as JSON; warnings go to stderr.\n";
    return s.str();
}

}  // namespace isolab::cli
