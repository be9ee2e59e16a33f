// JSON forms of values, parameter tables, reports and the plugin list.
#include "isolab/plugin/Json.h"

#include "isolab/plugin/Algorithm.h"
#include "isolab/plugin/PluginHost.h"
#include "isolab/plugin/Version.h"

namespace isolab::plugin {

using nlohmann::json;

json valueToJson(const Value& value) {
    struct Visitor {
        json operator()(bool b) const { return b; }
        json operator()(std::int64_t i) const { return i; }
        json operator()(double d) const { return d; }
        json operator()(const std::string& s) const { return s; }
        json operator()(const Vec3& v) const { return json::array({v[0], v[1], v[2]}); }
        json operator()(const std::vector<double>& list) const { return json(list); }
        json operator()(const NodeRef& r) const { return json{{"node", r.id}}; }
    };
    return std::visit(Visitor{}, value);
}

Result<Value> valueFromJson(const json& j, const ParameterSpec* spec, const std::string& location) {
    Value value;
    if (j.is_boolean()) value = j.get<bool>();
    else if (j.is_number_integer() && j.is_number_unsigned() && j.get<std::uint64_t>() > std::uint64_t(INT64_MAX))
        return Result<Value>::failure("whole number out of range", location);
    else if (j.is_number_integer()) value = j.get<std::int64_t>();
    else if (j.is_number_float()) value = j.get<double>();
    else if (j.is_string()) value = j.get<std::string>();
    else if (j.is_array()) {
        std::vector<double> list;
        for (const auto& e : j) {
            if (!e.is_number()) return Result<Value>::failure("arrays hold numbers only", location);
            list.push_back(e.get<double>());
        }
        value = std::move(list);
    } else if (j.is_object() && j.size() == 1 && j.contains("node") && j["node"].is_number_unsigned()) {
        value = NodeRef{j["node"].get<NodeId>()};
    } else {
        return Result<Value>::failure("not a value (" + std::string(j.type_name()) + ")", location);
    }
    if (!spec) return value;
    auto checked = checkParameterValue(*spec, value);
    if (!checked) return Result<Value>::failure(checked.errorText(), location);
    return checked;
}

json parameterSpecToJson(const ParameterSpec& spec) {
    json j{{"name", spec.name}, {"type", parameterTypeName(spec.type)}, {"required", spec.required()}};
    if (!spec.label.empty()) j["label"] = spec.label;
    if (!spec.help.empty()) j["help"] = spec.help;
    if (!spec.units.empty()) j["units"] = spec.units;
    if (spec.defaultValue) j["default"] = valueToJson(*spec.defaultValue);
    if (spec.minimum) j["minimum"] = *spec.minimum;
    if (spec.maximum) j["maximum"] = *spec.maximum;
    if (spec.exclusiveMinimum) j["exclusive_minimum"] = true;
    if (spec.exclusiveMaximum) j["exclusive_maximum"] = true;
    if (!spec.choices.empty()) j["choices"] = spec.choices;
    if (spec.type == ParameterType::Path) {
        j["role"] = spec.pathRole == PathRole::Input ? "input" : spec.pathRole == PathRole::Output ? "output" : "folder";
        if (!spec.extensions.empty()) j["extensions"] = spec.extensions;
    }
    if (!spec.nodeType.empty()) j["node_type"] = spec.nodeType;
    if (spec.listSize) j["list_size"] = *spec.listSize;
    if (spec.listMultiple > 1) j["list_multiple"] = spec.listMultiple;
    return j;
}

json algorithmToJson(const Algorithm& algorithm) {
    const AlgorithmInfo info = algorithm.info();
    json parameters = json::array();
    for (const auto& p : algorithm.parameters()) parameters.push_back(parameterSpecToJson(p));
    return {{"id", info.id},           {"label", info.label},   {"summary", info.summary}, {"category", info.category},
            {"verb", info.verb},       {"positionals", info.positionals}, {"parameters", parameters}};
}

json reportToJson(const std::map<std::string, Value>& report) {
    json j = json::object();
    for (const auto& [key, value] : report) j[key] = valueToJson(value);
    return j;
}

std::map<std::string, Value> reportFromJson(std::string_view jsonObject) {
    std::map<std::string, Value> report;
    const json j = json::parse(jsonObject, nullptr, false);
    if (!j.is_object()) return report;
    for (const auto& [key, item] : j.items()) {
        auto value = valueFromJson(item, nullptr, key);
        report[key] = value ? std::move(*value) : Value(item.dump());
    }
    return report;
}

Result<ParameterValues> parameterValuesFromJson(const json& j, const std::vector<ParameterSpec>& specs, const std::string& owner) {
    if (!j.is_object()) return Result<ParameterValues>::failure("parameters must be a JSON object", owner);
    ParameterValues given;
    std::vector<Diagnostic> problems;
    for (const auto& [key, item] : j.items()) {
        auto value = valueFromJson(item, nullptr, owner + ": /" + key);
        if (!value) problems.insert(problems.end(), value.diagnostics().begin(), value.diagnostics().end());
        else given.set(key, std::move(*value));
    }
    if (!problems.empty()) return Result<ParameterValues>::failure(std::move(problems));
    return validateParameters(specs, given, owner);
}

namespace {
json contributionJson(const Contribution& c) {
    return {{"algorithms", c.algorithms}, {"verbs", c.verbs}, {"node_types", c.nodeTypes},
            {"importers", c.importers},   {"exporters", c.exporters}, {"renderers", c.renderers},
            {"video_exporters", c.videoExporters}};
}
}  // namespace

json pluginReportJson(const PluginHost& host) {
    json j;
    j["api_version"] = apiVersionText(kApiVersionMajor, kApiVersionMinor);
    json folders = json::array();
    for (const auto& f : host.searchedFolders()) folders.push_back(f.string());
    j["search_path"] = folders;
    // Every algorithm with its parameter table, for the host's own ("core") and each plugin's.
    auto algorithmsJson = [&](const Contribution& c) {
        json algorithms = json::array();
        for (const auto& id : c.algorithms)
            if (const Algorithm* a = host.registry().algorithm(id)) algorithms.push_back(algorithmToJson(*a));
        return algorithms;
    };
    const Contribution core = host.registry().contributionOf("core");
    j["builtin"] = contributionJson(core);
    j["builtin"]["algorithms"] = algorithmsJson(core);
    json plugins = json::array();
    for (const auto& p : host.loaded()) {
        json entry{{"name", p.name},
                   {"version", p.version},
                   {"api_version", apiVersionText(p.apiVersionMajor, p.apiVersionMinor)},
                   {"path", p.path.string()},
                   {"description", p.description}};
        entry.update(contributionJson(p.contribution));
        entry["algorithms"] = algorithmsJson(p.contribution);
        plugins.push_back(std::move(entry));
    }
    j["plugins"] = plugins;
    json failed = json::array();
    for (const auto& f : host.failed()) failed.push_back({{"path", f.path.string()}, {"name", f.name}, {"reason", f.reason}});
    j["failed"] = failed;
    return j;
}

}  // namespace isolab::plugin
