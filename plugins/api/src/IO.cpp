#include "isolab/plugin/IO.h"

#include <algorithm>
#include <cctype>

namespace isolab::plugin {

namespace {
std::string lower(std::string s) {
    for (auto& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    return s;
}
}  // namespace

std::string lowerExtension(const std::filesystem::path& path) { return lower(path.extension().string()); }

bool matchesExtension(const std::filesystem::path& path, const std::vector<std::string>& extensions) {
    const std::string name = lower(path.filename().string());
    return std::any_of(extensions.begin(), extensions.end(), [&](const std::string& e) {
        const std::string ext = lower(e);
        return name.size() > ext.size() && name.compare(name.size() - ext.size(), ext.size(), ext) == 0;
    });
}

}  // namespace isolab::plugin
