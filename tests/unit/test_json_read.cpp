// The one JSON reading policy (common/json_read.h) and the two readers built on it: the
// voltex_bench report (--from-json) and the dump's info.json (voltex_reference).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "bench/report.h"
#include "common/json_read.h"
#include "gpu/vk_check.h"
#include "reference/embree_reference.h"

namespace voltex {
namespace {

namespace fs = std::filesystem;

// A file under the system temp directory, removed at the end of the test.
struct TempFile {
    fs::path path;
    explicit TempFile(const std::string& text)
        : path(fs::temp_directory_path() /
               ("voltex_json_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()) +
                ".json")) {
        std::ofstream(path) << text;
    }
    ~TempFile() { fs::remove(path); }
};

TEST(JsonRead, KeepsMembersInFileOrder) {
    const nlohmann::ordered_json doc = parseJsonDocument(R"({"b": 1, "a": {"z": [1, 2], "y": null}})", "x.json");
    EXPECT_EQ(doc.begin().key(), "b");
    EXPECT_EQ(doc["a"].begin().key(), "z");
}

TEST(JsonRead, RejectsDuplicateKeysAtAnyDepth) {
    for (const char* text : {R"({"a": 1, "a": 1})", R"({"x": {"a": 1, "b": 2, "a": 3}})",
                             R"([{"k": 1}, {"k": 2, "k": 2}])"}) {
        try {
            parseJsonDocument(text, "d.json");
            ADD_FAILURE() << "accepted " << text;
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()).rfind("d.json: the key \"", 0), 0u) << e.what();
            EXPECT_NE(std::string(e.what()).find("appears twice"), std::string::npos) << e.what();
        }
    }
    // The same key in sibling or nested objects is not a duplicate.
    EXPECT_NO_THROW(parseJsonDocument(R"([{"k": 1}, {"k": 2}, {"k": {"k": 3}}])", "d.json"));
}

TEST(JsonRead, MalformedTextIsOneSentenceNamingTheFileAndLine) {
    for (const char* text : {"{\n\"a\": tru}", "{\"a\": 1,}", "{\"a\": 1} x", "", "{\"a\": 1e999}",
                             "{/* no */ \"a\": 1}", "{\"a\": NaN}"}) {
        try {
            parseJsonDocument(text, "DIR/f.json");
            ADD_FAILURE() << "accepted " << text;
        } catch (const std::runtime_error& e) {
            const std::string msg = e.what();
            EXPECT_EQ(msg.rfind("DIR/f.json: ", 0), 0u) << msg;
            EXPECT_EQ(msg.find('\n'), std::string::npos) << msg;
            EXPECT_EQ(msg.find("[json.exception"), std::string::npos) << msg;
        }
    }
    try {
        parseJsonDocument("{\n\"a\": tru}", "f.json");
    } catch (const std::runtime_error& e) {
        EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
    }
}

// Both readers go through parseJsonDocument, so a file that is ambiguous or broken for one is
// so for the other: each says so in one sentence naming the file.
TEST(JsonRead, BenchReportAndDumpInfoTreatBadFilesAlike) {
    const std::string duplicate = R"({"schema": "voltex_bench/1", "scale": 1, "scale": 2})";
    for (const std::string& text : {duplicate, std::string(R"({"schema": "voltex_bench/1",})")}) {
        TempFile file(text);
        try {
            bench::readJson(file.path.string());
            ADD_FAILURE() << "bench accepted " << text;
        } catch (const UserError& e) {
            EXPECT_EQ(std::string(e.what()).rfind(file.path.string() + ": ", 0), 0u) << e.what();
        }
        try {
            reference::parseDumpInfo(text, file.path.string());
            ADD_FAILURE() << "info.json reader accepted " << text;
        } catch (const std::runtime_error& e) {
            EXPECT_EQ(std::string(e.what()).rfind(file.path.string() + ": ", 0), 0u) << e.what();
        }
    }
}

// --from-json refuses with exit code 2 whatever is wrong with the file: malformed JSON (it
// exited 1) or a report with no configuration (it printed empty tables and exited 0).
TEST(BenchReportJson, BadReportsExitTwo) {
    for (const char* text : {R"({"schema": "voltex_bench/1",)", R"({"schema": "voltex_bench/1"})",
                             R"({"schema": "voltex_bench_soft/1", "configs": []})"}) {
        TempFile file(text);
        try {
            bench::readJson(file.path.string());
            ADD_FAILURE() << "accepted " << text;
        } catch (const UserError& e) {
            EXPECT_EQ(e.exitCode, 2) << e.what();
            if (std::string(text).find("soft") != std::string::npos) {  // said for what it is
                EXPECT_NE(std::string(e.what()).find("a voltex_bench --soft report"), std::string::npos) << e.what();
            }
        }
    }
}

// The per-pass table shows every pass the frame holds (exposure and fxaa were left out, so its
// columns did not add up to the frame), known ones in frame order, any other after them.
TEST(BenchReportJson, TheTableShowsEveryPassOfTheFrame) {
    bench::BenchReport r;
    bench::ConfigResult c;
    c.scene = "default";
    c.width = 64;
    c.height = 36;
    c.backend = "rayquery";
    for (const char* pass : {"fxaa", "gbuffer", "skinning", "rt_shadow", "lighting", "exposure", "tonemap"})
        c.passes.push_back({pass, bench::summarize({1.0})});
    r.configs.push_back(c);
    std::ostringstream out;
    bench::printReport(r, out);
    const std::string table = out.str();
    size_t at = 0;
    for (const char* pass : {"gbuffer", "rt_shadow", "lighting", "exposure", "tonemap", "fxaa", "skinning", "frame"}) {
        const size_t found = table.find(pass, at);
        ASSERT_NE(found, std::string::npos) << pass << " missing or out of order:\n" << table;
        at = found;
    }
}

TEST(BenchReportJson, RoundTripsAndKeepsThePassOrder) {
    bench::BenchReport r;
    r.device = "llvmpipe \"quoted\"";
    r.frames = 5;
    r.validation = true;
    r.loadBefore = 1.5;
    bench::ConfigResult c;
    c.scene = "tri10k";
    c.width = 320;
    c.height = 180;
    c.backend = "rayquery";
    for (const char* pass : {"gbuffer", "shadow_map", "rt_shadow", "lighting", "tonemap"})
        c.passes.push_back({pass, bench::summarize({1.0, 2.0, 3.0})});
    c.rt = true;
    c.rays = 1234;
    c.accel.blasBytes = uint64_t(1) << 40;
    r.configs.push_back(c);
    TempFile file("");
    bench::writeJson(r, file.path.string());

    const bench::BenchReport back = bench::readJson(file.path.string());
    EXPECT_EQ(back.device, r.device);
    EXPECT_EQ(back.frames, 5u);
    EXPECT_TRUE(back.validation);
    EXPECT_EQ(back.loadBefore, 1.5);
    EXPECT_EQ(back.loadAfter, -1.0);  // written as -1, the "not measured" value
    ASSERT_EQ(back.configs.size(), 1u);
    const bench::ConfigResult& b = back.configs[0];
    ASSERT_EQ(b.passes.size(), c.passes.size());
    for (size_t i = 0; i < c.passes.size(); ++i) EXPECT_EQ(b.passes[i].name, c.passes[i].name);
    EXPECT_EQ(b.passes[0].ms.median, 2.0);
    EXPECT_TRUE(b.rt);
    EXPECT_EQ(b.rays, 1234u);
    EXPECT_EQ(b.accel.blasBytes, uint64_t(1) << 40);
}

}  // namespace
}  // namespace voltex
