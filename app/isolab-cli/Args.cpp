#include "Args.h"

#include <sstream>

namespace isolab::cli {

std::optional<ParsedArgs> parseArgs(const VerbSpec& spec, const std::vector<std::string>& args, std::string& error) {
    ParsedArgs parsed;
    auto findLong = [&](const std::string& name) -> const OptionSpec* {
        for (const auto& o : spec.options)
            if (o.name == name) return &o;
        return nullptr;
    };
    auto findShort = [&](char c) -> const OptionSpec* {
        for (const auto& o : spec.options)
            if (o.shortName == c) return &o;
        return nullptr;
    };
    for (std::size_t i = 0; i < args.size(); ++i) {
        const std::string& a = args[i];
        if (a == "--help" || a == "-h") {
            parsed.help = true;
            return parsed;
        }
        const OptionSpec* option = nullptr;
        std::optional<std::string> inlineValue;
        if (a.rfind("--", 0) == 0 && a.size() > 2) {
            std::string name = a.substr(2);
            if (auto eq = name.find('='); eq != std::string::npos) {
                inlineValue = name.substr(eq + 1);
                name = name.substr(0, eq);
            }
            option = findLong(name);
            if (!option) {
                error = "unknown option '--" + name + "' for '" + spec.name + "'";
                return std::nullopt;
            }
        } else if (a.size() == 2 && a[0] == '-' && !(a[1] >= '0' && a[1] <= '9')) {
            option = findShort(a[1]);
            if (!option) {
                error = "unknown option '" + a + "' for '" + spec.name + "'";
                return std::nullopt;
            }
        } else {
            parsed.positionals.push_back(a);
            continue;
        }
        if (option->takesValue) {
            if (inlineValue) {
                parsed.values[option->name] = *inlineValue;
            } else {
                if (i + 1 >= args.size()) {
                    error = "option '--" + option->name + "' needs a value (" + option->valueName + ")";
                    return std::nullopt;
                }
                parsed.values[option->name] = args[++i];
            }
        } else {
            if (inlineValue) {
                error = "option '--" + option->name + "' takes no value";
                return std::nullopt;
            }
            parsed.values[option->name] = "";
        }
    }
    if (parsed.positionals.size() != spec.positionals.size()) {
        std::ostringstream s;
        if (parsed.positionals.size() < spec.positionals.size())
            s << "'" << spec.name << "' needs " << spec.positionals[parsed.positionals.size()];
        else
            s << "unexpected argument '" << parsed.positionals[spec.positionals.size()] << "'";
        error = s.str();
        return std::nullopt;
    }
    for (const auto& o : spec.options)
        if (o.required && !parsed.has(o.name)) {
            error = "'" + spec.name + "' needs --" + o.name + " " + o.valueName;
            return std::nullopt;
        }
    return parsed;
}

std::string verbHelp(const VerbSpec& spec) {
    std::ostringstream s;
    s << "usage: isolab-cli " << spec.name;
    for (const auto& p : spec.positionals) s << " " << p;
    for (const auto& o : spec.options) {
        s << " " << (o.required ? "" : "[") << "--" << o.name;
        if (o.takesValue) s << " " << o.valueName;
        s << (o.required ? "" : "]");
    }
    s << "\n\n" << spec.summary << "\n";
    if (!spec.options.empty()) {
        s << "\noptions:\n";
        for (const auto& o : spec.options) {
            std::string left = "  ";
            if (o.shortName) left += std::string("-") + o.shortName + ", ";
            left += "--" + o.name + (o.takesValue ? " " + o.valueName : "");
            if (left.size() < 28) left.resize(28, ' ');
            else left += "  ";
            s << left << o.help << "\n";
        }
    }
    if (!spec.details.empty()) s << "\n" << spec.details << "\n";
    return s.str();
}

}  // namespace isolab::cli
