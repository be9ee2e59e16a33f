// isolab-golden: regenerates the golden files of tests/data (golden.json says how) into a
// temporary folder and compares each with its golden file; --update copies the ones that differ
// (or are new) over tests/data. Run through scripts/golden, which builds what it needs first.
// Exit status: 0 every file matches (or was updated), 1 some differ, 2 usage, 3 a file could not
// be made.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>
#include <vector>

#include "Golden.h"
#include "TempDir.h"

namespace fs = std::filesystem;
using namespace isolab;

namespace {
const char* kUsage =
    "usage: isolab-golden [--update] [--data DIR] [--keep DIR] [FILE...]\n"
    "  regenerates the golden files listed in DIR/golden.json (default: the source tree's tests/data)\n"
    "  into a temporary folder and prints, per file, whether it matches and the measured differences.\n"
    "  --update   copy each file that differs (or is new) over DIR and say what changed\n"
    "  --keep DIR leave the regenerated files in DIR\n"
    "  FILE...    only these entries (names as in golden.json)\n";
}  // namespace

int main(int argc, char** argv) {
    bool update = false;
    fs::path data = ISOLAB_TEST_DATA_DIR, keep;
    std::vector<std::string> only;
    for (int i = 1; i < argc; ++i) {
        const std::string a = argv[i];
        if (a == "--update") update = true;
        else if ((a == "--data" || a == "--keep") && i + 1 < argc) (a == "--data" ? data : keep) = argv[++i];
        else if (a == "--help" || a == "-h") return std::fputs(kUsage, stdout), 0;
        else if (a.rfind("-", 0) == 0) return std::fprintf(stderr, "isolab-golden: unknown option '%s'\n%s", a.c_str(), kUsage), 2;
        else only.push_back(a);
    }
    auto entries = golden::readManifest(data / "golden.json");
    if (!entries) return std::fprintf(stderr, "isolab-golden: %s\n", entries.errorText().c_str()), 3;

    test::TempDir temp;
    const fs::path out = keep.empty() ? temp / "new" : keep;
    const golden::Folders folders{data, out, temp / "work"};
    const golden::Programs programs{ISOLAB_SYNTH, ISOLAB_CLI, ISOLAB_PLUGIN_DIR};
    std::printf("golden: %s (%zu files), regenerated in %s\n", (data / "golden.json").string().c_str(), entries->size(), out.string().c_str());
    int differ = 0, failed = 0, changed = 0;
    for (const auto& entry : *entries) {
        if (!only.empty() && std::find(only.begin(), only.end(), entry.file) == only.end()) continue;
        if (entry.kind == "session" && !golden::canWriteSessions()) {
            std::printf("%-26s skipped    this build has no app (ISOLAB_BUILD_APP=OFF)\n", entry.file.c_str());
            continue;
        }
        if (auto made = golden::regenerate(entry, folders, programs); !made) {
            std::printf("%-26s FAILED     %s\n", entry.file.c_str(), made.errorText().c_str());
            ++failed;
            continue;
        }
        const fs::path goldenFile = data / entry.file, fresh = out / entry.file;
        const bool existed = fs::exists(goldenFile);
        const auto result = golden::compare(entry, goldenFile, fresh);
        const char* status = result.match ? "match" : "DIFFERS";
        if (update && !result.match) {
            std::error_code ec;
            fs::create_directories(goldenFile.parent_path(), ec);
            fs::copy_file(fresh, goldenFile, fs::copy_options::overwrite_existing, ec);
            if (ec) {
                std::printf("%-26s FAILED     cannot write %s: %s\n", entry.file.c_str(), goldenFile.string().c_str(), ec.message().c_str());
                ++failed;
                continue;
            }
            status = existed ? "updated" : "new";
            ++changed;
        } else if (!result.match) {
            ++differ;
        }
        std::printf("%-26s %-10s %s\n", entry.file.c_str(), status, existed ? result.summary.c_str() : "(no golden file before)");
    }
    for (const auto& name : golden::unlistedFiles(data, *entries)) std::printf("%-26s unlisted   not in golden.json\n", name.c_str());
    if (update) std::printf("golden: %d updated, %d failed\n", changed, failed);
    else std::printf("golden: %d differ, %d failed%s\n", differ, failed, differ ? " (scripts/golden --update takes the new files)" : "");
    return failed ? 3 : differ ? 1 : 0;
}
