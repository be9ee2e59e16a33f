#pragma once
/// @file Json.h
/// @brief JSON forms of values, parameter tables, reports and the plugin list (nlohmann::json), as
/// isolab-cli prints them and spec files are read.

#include <map>
#include <string>
#include <string_view>
#include <vector>

#include <nlohmann/json.hpp>

#include "isolab/geom/Result.h"
#include "isolab/plugin/Parameter.h"

namespace isolab::plugin {

class PluginHost;
class Algorithm;

/// bool, integer, real, string, array of reals, {"node": id}.
nlohmann::json valueToJson(const Value& value);
/// The inverse; with @p spec, typed and checked by it. @p location names the value in messages.
Result<Value> valueFromJson(const nlohmann::json& json, const ParameterSpec* spec, const std::string& location);

nlohmann::json parameterSpecToJson(const ParameterSpec& spec);
nlohmann::json algorithmToJson(const Algorithm& algorithm);
nlohmann::json reportToJson(const std::map<std::string, Value>& report);
/// A run's JSON report (Context::reportJson, an object) as a flat report for a GUI panel: each
/// top-level key whose value is a Value (valueFromJson) as that value, anything else (nested
/// objects, null, mixed arrays) as its compact JSON text. Empty for text that is not an object.
std::map<std::string, Value> reportFromJson(std::string_view jsonObject);

/// Reads an object of parameter values (e.g. from a spec file) and validates it against @p specs.
Result<ParameterValues> parameterValuesFromJson(const nlohmann::json& json, const std::vector<ParameterSpec>& specs,
                                                const std::string& owner);

/// { api_version, search_path, builtin {...}, plugins [{name, version, api_version, path, description,
///   algorithms [{id, verb, ...parameters}], verbs, node_types, importers, exporters}],
///   failed [{path, name, reason}] }
nlohmann::json pluginReportJson(const PluginHost& host);

}  // namespace isolab::plugin
