// heft recognize-eval end to end on a subset of the real museum photographs
// (../shared/data/recognition/museum; skipped without it), recognize --images, and bad truth files.
#include "cli_runner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <fstream>
#include <map>

using namespace heft::test;
namespace fs = std::filesystem;

namespace {

const char* kMuseum = "recognition/museum";

// The subset: five photos (two with two paintings, one of a painting that is not among the
// models) and the models they show plus three others, as distractors.
const std::vector<std::string> kQueries{"00000", "00002", "00003", "00018", "00020"};
const std::vector<std::string> kModels{"bbdd_00048", "bbdd_00251", "bbdd_00032", "bbdd_00252", "bbdd_00182",
                                       "bbdd_00117", "bbdd_00272", "bbdd_00012", "bbdd_00076", "bbdd_00161"};

std::string learnSubset(const fs::path& dir) {
    auto db = (dir / "museum.heftdb").string();
    for (const auto& m : kModels) {
        auto r = runHeft({"learn-image", "--db", db, "--name", m, "--image",
                          (shared(kMuseum) / "models" / (m + ".jpg")).string()});
        EXPECT_EQ(r.exitCode, 0) << r.err;
    }
    return db;
}

// The museum's truth.json restricted to the subset's photos.
fs::path subsetTruth(const fs::path& dir) {
    nlohmann::json all = readJson(shared(kMuseum) / "truth.json"), out = {{"queries", nlohmann::json::object()}};
    for (const auto& q : kQueries) out["queries"][q] = all["queries"][q];
    auto p = dir / "truth.json";
    std::ofstream(p) << out.dump();
    return p;
}

const char* kGrocery = "recognition/grocery";

// Eight products, look-alike pairs among them (the Alpro soy milks, the Arla milks), two photos each.
const std::vector<std::string> kProducts{"Alpro-Fresh-Soy-Milk", "Alpro-Shelf-Soy-Milk", "Arla-Lactose-Medium-Fat-Milk",
                                         "Arla-Medium-Fat-Milk", "Bravo-Apple-Juice", "Oatly-Oat-Milk",
                                         "Tropicana-Mandarin-Morning", "Yoggi-Vanilla-Yoghurt"};

}  // namespace

// Issue 38: the grocery set's identity-only truth ("corners": null) and, in the same run, every
// 4th product left out of the database: its photos show unknown products.
TEST(CliRecognizeEval, GroceryIdentityTruthAndHeldOutProducts) {
    HEFT_SKIP_WITHOUT("recognition/grocery/truth.json");
    auto dir = scratch("grocery-eval");
    auto db = (dir / "grocery.heftdb").string();
    for (const auto& m : kProducts) {
        auto r = runHeft({"learn-image", "--db", db, "--name", m, "--image", (shared(kGrocery) / "models" / (m + ".jpg")).string()});
        ASSERT_EQ(r.exitCode, 0) << r.err;
    }
    nlohmann::json all = readJson(shared(kGrocery) / "truth.json"), out = {{"queries", nlohmann::json::object()}};
    std::map<std::string, int> taken;
    for (const auto& [photo, instances] : all["queries"].items()) {
        const std::string product = instances[0]["model"].get<std::string>();
        if (std::find(kProducts.begin(), kProducts.end(), product) != kProducts.end() && taken[product]++ < 2)
            out["queries"][photo] = instances;
    }
    ASSERT_EQ(out["queries"].size(), 16u);
    std::ofstream(dir / "truth.json") << out.dump();
    auto json = dir / "eval.json";
    auto r = runHeft({"recognize-eval", "--db", db, "--images", (shared(kGrocery) / "queries").string(), "--truth",
                      (dir / "truth.json").string(), "--json", json.string(), "--holdout", "4"});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(json);
    EXPECT_EQ(j["scoring"], "identity");
    EXPECT_EQ(j["images"], 16);
    EXPECT_EQ(j["known_instances"], 16);
    EXPECT_EQ(j["correct"].get<int>() + j["missed"].get<int>(), 16);
    EXPECT_GE(j["recall"].get<double>(), 0.5) << r.out;
    const auto& h = j["holdout"];
    EXPECT_EQ(h["k"], 4);
    EXPECT_EQ(h["held_out"], nlohmann::json({"Arla-Medium-Fat-Milk", "Yoggi-Vanilla-Yoghurt"}));
    EXPECT_EQ(h["held_out_photos"], 4);
    EXPECT_EQ(h["known_instances"], 12);
    EXPECT_LE(h["held_out_photos_with_detection"].get<int>(), 4);
    for (const char* key : {"precision", "recall"}) EXPECT_TRUE(h[key].is_number()) << key;
    EXPECT_NE(r.out.find("every 4-th product held out (2)"), std::string::npos) << r.out;
    // Bad values are refused by name.
    auto bad = runHeft({"recognize-eval", "--db", db, "--images", (shared(kGrocery) / "queries").string(), "--truth",
                        (dir / "truth.json").string(), "--json", json.string(), "--holdout", "1"});
    EXPECT_EQ(bad.exitCode, 2);
    EXPECT_NE(bad.err.find("--holdout must be 2 to 1000"), std::string::npos) << bad.err;
}

TEST(CliRecognizeEval, MuseumSubsetIsFoundWithoutFalseDetections) {
    HEFT_SKIP_WITHOUT("recognition/museum/truth.json");
    auto dir = scratch("museum-eval");
    auto db = learnSubset(dir);
    auto truth = subsetTruth(dir);
    auto json = dir / "eval.json";
    auto r = runHeft({"recognize-eval", "--db", db, "--images", (shared(kMuseum) / "queries").string(), "--truth",
                      truth.string(), "--json", json.string(), "--draw", (dir / "draw").string()});
    ASSERT_EQ(r.exitCode, 0) << r.err;
    auto j = readJson(json);
    EXPECT_EQ(j["images"], 5);
    EXPECT_EQ(j["known_instances"], 7);
    EXPECT_EQ(j["unknown_instances"], 1);
    EXPECT_GE(j["recall"].get<double>(), 0.95) << j.dump(1);
    EXPECT_GE(j["precision"].get<double>(), 0.97) << j.dump(1);
    EXPECT_EQ(j["unknown_with_detection"], 0);
    for (const auto& im : j["per_image"]) {
        EXPECT_TRUE(fs::exists(dir / "draw" / (im["image"].get<std::string>() + ".jpg")));
        for (const auto& d : im["detections"]) {
            EXPECT_EQ(d["corners"].size(), 4u);
            if (d["verdict"] == "correct") {
                EXPECT_GE(d["iou"].get<double>(), 0.5);
            }
        }
    }
    EXPECT_TRUE(j["timings_ms"].contains("index"));
    EXPECT_NE(r.out.find("precision"), std::string::npos);
    // The first run built the KD-trees and kept them beside the database.
    EXPECT_EQ(j["index_source"], "built");
    EXPECT_EQ(j["feature_store"], "written");
    EXPECT_EQ(j["index_library"], "hnswlib");
    EXPECT_TRUE(fs::exists(db + ".hnsw"));
    EXPECT_TRUE(fs::exists(db + ".features"));

    // The same photos one by one through `recognize --images`: the same paintings.
    auto batch = dir / "batch.json";
    fs::create_directories(dir / "photos");
    for (const auto& q : kQueries) fs::copy_file(shared(kMuseum) / "queries" / (q + ".jpg"), dir / "photos" / (q + ".jpg"));
    auto b = runHeft({"recognize", "--db", db, "--images", (dir / "photos").string(), "--json", batch.string()});
    ASSERT_EQ(b.exitCode, 0) << b.err;
    auto bj = readJson(batch);
    ASSERT_EQ(bj["images"].size(), kQueries.size());
    size_t found = 0;
    for (const auto& im : bj["images"]) found += im["detections"].size();
    EXPECT_EQ(found, size_t(j["detections"].get<int>()));
    EXPECT_EQ(bj["index_source"], "loaded") << "the database is unchanged: its index is reused";
    EXPECT_EQ(bj["feature_store"], "loaded") << "and its features mapped, not read again";

    // The same evaluation again loads the index and finds the same; a changed database rebuilds it.
    auto again = dir / "again.json";
    ASSERT_EQ(runHeft({"recognize-eval", "--db", db, "--images", (shared(kMuseum) / "queries").string(), "--truth",
                       truth.string(), "--json", again.string()}).exitCode, 0);
    auto aj = readJson(again);
    EXPECT_EQ(aj["index_source"], "loaded");
    EXPECT_EQ(aj["correct"], j["correct"]);
    EXPECT_EQ(aj["false"], j["false"]);
    ASSERT_EQ(runHeft({"learn-image", "--db", db, "--name", "extra", "--image",
                       (shared(kMuseum) / "models" / "bbdd_00000.jpg").string()}).exitCode, 0);
    ASSERT_EQ(runHeft({"recognize-eval", "--db", db, "--images", (shared(kMuseum) / "queries").string(), "--truth",
                       truth.string(), "--json", again.string()}).exitCode, 0);
    EXPECT_EQ(readJson(again)["index_source"], "built");
    EXPECT_EQ(readJson(again)["feature_store"], "written") << "a changed database: its store is stale";
}

TEST(CliRecognizeEval, BadTruthFilesAreRefused) {
    HEFT_SKIP_WITHOUT("recognition/box.png");
    auto dir = scratch("museum-eval-bad");
    auto db = (dir / "objects.heftdb").string();
    ASSERT_EQ(runHeft({"learn-image", "--db", db, "--name", "box", "--image", shared("recognition/box.png").string()}).exitCode, 0);
    fs::create_directories(dir / "images");
    fs::copy_file(shared("recognition/box_in_scene.png"), dir / "images" / "scene.png");
    auto attempt = [&](const std::string& text) {
        auto p = dir / "truth.json";
        std::ofstream(p) << text;
        return runHeft({"recognize-eval", "--db", db, "--images", (dir / "images").string(), "--truth", p.string(),
                        "--json", (dir / "out.json").string()});
    };
    const std::string square = "[[0,0],[10,0],[10,10],[0,10]]";
    struct Case {
        std::string truth, message;
    } cases[] = {
        {"{\"queries\": {\"nothere\": [{\"model\": \"box\", \"corners\": " + square + "}]}}", "no image nothere.jpg"},
        {"{\"queries\": {\"scene\": [{\"model\": \"box\", \"corners\": [[0,0],[10,0],[10,10]]}]}}", "at least 4 points, got 3"},
        {"{\"queries\": {\"scene\": [{\"model\": \"vase\", \"corners\": " + square + "}]}}", "object 'vase' is not in the database"},
        {"{\"queries\": {\"scene\": [{\"model\": \"box\", \"corners\": [[0,0],[10,\"a\"],[10,10],[0,10]]}]}}", "two numbers"},
        {"{\"queries\": [1, 2]}", "expected an object with \"queries\""},
        {"{\"queries\": {\"scene\": [{\"corners\": " + square + "}]}}", "no \"model\""},
        {"not json", "not valid JSON"},
    };
    for (const auto& c : cases) {
        auto r = attempt(c.truth);
        EXPECT_EQ(r.exitCode, 2) << c.truth;
        EXPECT_NE(r.err.find(c.message), std::string::npos) << c.truth << "\n" << r.err;
        EXPECT_NE(r.err.find("truth.json"), std::string::npos) << r.err;
        EXPECT_FALSE(fs::exists(dir / "out.json"));
    }
    // And a good one scores the box.
    auto ok = attempt("{\"queries\": {\"scene\": [{\"model\": \"box\", \"corners\": [[119,161],[285,175],[268,299],[90,272]]}]}}");
    ASSERT_EQ(ok.exitCode, 0) << ok.err;
    auto j = readJson(dir / "out.json");
    EXPECT_EQ(j["correct"], 1);
    EXPECT_EQ(j["false"], 0);
    auto both = runHeft({"recognize-eval", "--db", db, "--images", (dir / "images").string(), "--testset", db,
                         "--json", (dir / "x.json").string()});
    EXPECT_EQ(both.exitCode, 2);
}

// The layout check on real photographs: the plain blue canvas of photo 00016 (bbdd_00011) has
// too few distinctive SIFT features to be found by them, and is found by its layout among twenty
// references (enough pairs of unrelated paintings to know what chance gives); the painting beside
// it by its features; the unknown painting of photo 00000 by neither. Without the check: missed.
TEST(CliRecognizeEval, APlainCanvasIsFoundByItsLayout) {
    HEFT_SKIP_WITHOUT("recognition/museum/truth.json");
    auto dir = scratch("museum-layout");
    auto db = (dir / "museum.heftdb").string();
    std::vector<std::string> models = kModels;
    for (const char* m : {"bbdd_00011", "bbdd_00280", "bbdd_00000", "bbdd_00013", "bbdd_00047", "bbdd_00053",
                          "bbdd_00062", "bbdd_00081", "bbdd_00094", "bbdd_00127"})
        models.push_back(m);
    for (const auto& m : models)
        ASSERT_EQ(runHeft({"learn-image", "--db", db, "--name", m, "--image", (shared(kMuseum) / "models" / (m + ".jpg")).string()})
                      .exitCode, 0);
    nlohmann::json all = readJson(shared(kMuseum) / "truth.json"), subset = {{"queries", nlohmann::json::object()}};
    fs::create_directories(dir / "photos");
    for (const char* q : {"00000", "00016"}) {
        subset["queries"][q] = all["queries"][q];
        fs::copy_file(shared(kMuseum) / "queries" / (std::string(q) + ".jpg"), dir / "photos" / (std::string(q) + ".jpg"));
    }
    std::ofstream(dir / "truth.json") << subset.dump();
    auto eval = [&](std::vector<std::string> extra) {
        std::vector<std::string> args{"recognize-eval", "--db", db, "--images", (dir / "photos").string(), "--truth",
                                      (dir / "truth.json").string(), "--json", (dir / "eval.json").string()};
        args.insert(args.end(), extra.begin(), extra.end());
        auto r = runHeft(args);
        EXPECT_EQ(r.exitCode, 0) << r.err;
        return readJson(dir / "eval.json");
    };
    auto j = eval({});
    EXPECT_EQ(j["correct"], 2) << j.dump(1);
    EXPECT_EQ(j["false"], 0);
    EXPECT_EQ(j["unknown_with_detection"], 0);
    bool byLayout = false;
    for (const auto& im : j["per_image"])
        for (const auto& d : im["detections"])
            if (d["object"] == "bbdd_00011") {
                EXPECT_EQ(d["evidence"], "layout");
                EXPECT_EQ(d["verdict"], "correct");
                EXPECT_LT(d["log10_nfa"].get<double>(), 0);
                byLayout = true;
            }
    EXPECT_TRUE(byLayout);
    EXPECT_TRUE(j["timings_ms"]["per_image"].contains("layout_regions"));
    auto off = eval({"--set", "recog.layout=false"});
    EXPECT_EQ(off["correct"], 1);
    EXPECT_EQ(off["missed"], 1);
}
