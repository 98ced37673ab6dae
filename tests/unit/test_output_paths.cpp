// Output paths made ready before any work (scene/output_paths.h): one sentence naming the flag.
#include <gtest/gtest.h>

#include "common/errors.h"
#include "scene/output_paths.h"
#include "temp_dir.h"

namespace voltex {
namespace {

std::string errorOf(const std::function<void()>& f) {
    try {
        f();
    } catch (const UserError& e) {
        return e.what();
    }
    return "no error";
}

TEST(OutputPaths, CreatesWhatIsMissingAndNamesTheFlagWhenItCannot) {
    TempDir tmp;
    prepareOutputFile("--out", tmp.path() / "a" / "b" / "x.png");
    EXPECT_TRUE(std::filesystem::is_directory(tmp.path() / "a" / "b"));
    createOutputDirectory("--images", tmp.path() / "imgs");
    EXPECT_TRUE(std::filesystem::is_directory(tmp.path() / "imgs"));
    prepareOutputFile("--json", "relative.json");  // the working directory

    const std::filesystem::path file = tmp.write("file", "x");
    EXPECT_EQ(errorOf([&] { prepareOutputFile("--out", file / "x.png"); }),
              "--out: cannot create the directory '" + file.string() + "' (Not a directory)");
    EXPECT_EQ(errorOf([&] { createOutputDirectory("--dump-dir", file); }),
              "--dump-dir: cannot create the directory '" + file.string() + "' (Not a directory)");
    EXPECT_EQ(errorOf([&] { prepareOutputFile("--json", tmp.path() / "imgs"); }),
              "--json: '" + (tmp.path() / "imgs").string() + "' is a directory, not a file name");
}

}  // namespace
}  // namespace voltex
