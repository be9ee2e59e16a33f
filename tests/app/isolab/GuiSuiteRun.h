#pragma once
// The [.gui] cases run in a second test_app process under xvfb-run, reporting as Catch's XML. This
// reads that report back: which cases failed, and each failed check with its file and line, so
// that the CTest log names the case even when it is cut short.
#include <sys/wait.h>

#include <cctype>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "RunProcess.h"

namespace isolab::test {

struct GuiCaseFailure {
    std::string name;     ///< the test case
    std::string details;  ///< its failed checks, exceptions and fatal conditions, one a line
};

struct GuiSuiteResult {
    int status = -1;    ///< std::system's status
    bool complete = false;  ///< the report reached its end (no crash, no kill)
    int casesRun = 0;
    std::vector<GuiCaseFailure> failures;
    std::string logTail;  ///< the last lines of stdout and stderr
    bool passed() const { return WIFEXITED(status) && WEXITSTATUS(status) == 0 && complete && failures.empty() && casesRun > 0; }
};

inline std::string xmlUnescape(std::string s) {
    const std::pair<const char*, char> entities[] = {{"&quot;", '"'}, {"&apos;", '\''}, {"&lt;", '<'}, {"&gt;", '>'}, {"&amp;", '&'}};
    for (const auto& [entity, c] : entities)
        for (std::size_t at = s.find(entity); at != std::string::npos; at = s.find(entity, at + 1)) s.replace(at, std::string(entity).size(), 1, c);
    return s;
}

/// The value of attribute @p name in the element starting at @p tag ("" when absent).
inline std::string xmlAttribute(const std::string& xml, std::size_t tag, const std::string& name) {
    const std::size_t end = xml.find('>', tag);
    const std::size_t at = xml.find(" " + name + "=\"", tag);
    if (at == std::string::npos || at > end) return {};
    const std::size_t from = at + name.size() + 3;
    return xmlUnescape(xml.substr(from, xml.find('"', from) - from));
}

/// The text of the first element @p element inside [from, to) ("" when absent).
inline std::string xmlText(const std::string& xml, std::size_t from, std::size_t to, const std::string& element) {
    const std::size_t open = xml.find("<" + element + ">", from);
    if (open == std::string::npos || open >= to) return {};
    const std::size_t begin = open + element.size() + 2;
    std::string text = xmlUnescape(xml.substr(begin, xml.find("</" + element + ">", begin) - begin));
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.back()))) text.pop_back();
    while (!text.empty() && std::isspace(static_cast<unsigned char>(text.front()))) text.erase(0, 1);
    return text;
}

/// Runs test_app's cases matching @p spec under xvfb-run (a 1024 × 768 screen) in @p dir.
inline GuiSuiteResult runGuiCases(const std::string& xvfbRun, const std::string& testApp, const std::string& spec, const std::string& dir) {
    GuiSuiteResult result;
    const std::string log = dir + "/log.txt", report = dir + "/report.xml";
    std::remove(report.c_str());
    const std::string command = shellQuote(xvfbRun) + " -a -f " + shellQuote(dir + "/Xauthority") + " -s '-screen 0 1024x768x24' " + shellQuote(testApp) +
                                " " + shellQuote(spec) + " -r xml -o " + shellQuote(report) + " >" + shellQuote(log) + " 2>&1";
    result.status = std::system(command.c_str());

    std::ifstream logIn(log);
    std::vector<std::string> lines;
    for (std::string line; std::getline(logIn, line);) lines.push_back(line);
    for (std::size_t i = lines.size() > 10 ? lines.size() - 10 : 0; i < lines.size(); ++i) result.logTail += lines[i] + '\n';

    std::ifstream in(report);
    std::stringstream buffer;
    buffer << in.rdbuf();
    const std::string xml = buffer.str();
    result.complete = xml.find("</Catch>") != std::string::npos;
    for (std::size_t at = xml.find("<TestCase "); at != std::string::npos; at = xml.find("<TestCase ", at + 1)) {
        ++result.casesRun;
        const std::size_t next = xml.find("<TestCase ", at + 1);
        const std::size_t end = std::min(next, xml.size());
        const std::string name = xmlAttribute(xml, at, "name");
        const std::size_t overall = xml.find("<OverallResult ", at);
        const bool failed = overall == std::string::npos || overall > end || xmlAttribute(xml, overall, "success") != "true";
        if (!failed) continue;
        GuiCaseFailure failure{name, {}};
        for (const char* element : {"<Expression ", "<Exception ", "<FatalErrorCondition "}) {
            for (std::size_t e = xml.find(element, at); e != std::string::npos && e < end; e = xml.find(element, e + 1)) {
                if (std::string(element) == "<Expression " && xmlAttribute(xml, e, "success") != "false") continue;
                const std::string where = xmlAttribute(xml, e, "filename") + ":" + xmlAttribute(xml, e, "line");
                const std::size_t close = xml.find('>', e);
                std::string what = std::string(element) == "<Expression "
                                       ? xmlText(xml, close, end, "Original") + "  with expansion: " + xmlText(xml, close, end, "Expanded")
                                       : xmlUnescape(xml.substr(close + 1, xml.find('<', close + 1) - close - 1));
                failure.details += where + ": " + what + '\n';
            }
        }
        if (overall == std::string::npos || overall > end) failure.details += "(the case did not finish: the process ended inside it)\n";
        result.failures.push_back(failure);
    }
    return result;
}

/// A Catch test spec matching exactly the case @p name (every special character escaped).
inline std::string exactCaseSpec(const std::string& name) {
    std::string spec;
    for (char c : name) {
        if (!std::isalnum(static_cast<unsigned char>(c)) && c != ' ') spec += '\\';
        spec += c;
    }
    return spec;
}

inline std::string describe(const std::vector<GuiCaseFailure>& failures) {
    std::string text;
    for (const auto& f : failures) text += "[" + f.name + "]\n" + f.details;
    return text;
}

}  // namespace isolab::test
