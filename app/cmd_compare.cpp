// heft compare: two (or more) object databases scored with the same recognizer on one labelled
// test set, side by side (the numbers the GUI's comparison view draws).
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/recog/comparison.h"

#include <cstdio>
#include <fstream>
#include <optional>

namespace heft::app {

int runCompare(int argc, char** argv) {
    Args args(argc, argv, 1, pipelineOptions({"db", "testset", "json", "csv"}), {"curve"});
    hw::Settings settings;
    applySettings(settings, args);
    std::vector<std::string> dbs = args.getAll("db");
    if (dbs.size() < 2) throw Error("heft compare needs two databases: --db A --db B");
    std::string testsetPath = args.require("testset");
    std::string jsonPath = args.require("json");
    // Open everything first: a bad file is reported before any work is done.
    std::vector<std::unique_ptr<db::ObjectDatabase>> open;
    for (const auto& p : dbs) open.push_back(std::make_unique<db::ObjectDatabase>(p, db::ObjectDatabase::Access::ReadOnly));
    std::vector<TestFrame> frames = loadTestSet(testsetPath, settings.sift, settings.stereo, [](size_t done, size_t total) {
        progress("compare: test image " + std::to_string(done) + "/" + std::to_string(total));
    });
    progressDone();

    nlohmann::json results = nlohmann::json::array();
    std::optional<std::ofstream> csv;
    if (args.has("csv")) {
        csv.emplace(args.require("csv"));
        if (!*csv) throw Error("cannot write " + args.require("csv"));
        *csv << "database,object,features,matched_right,matched_wrong,detected_fraction,images,detected_in\n";
    }
    for (size_t i = 0; i < open.size(); ++i) {
        DatabaseScore d = scoreDatabase(*open[i], frames, settings.recog, args.has("curve"));
        d.path = dbs[i];
        results.push_back(databaseScoreJson(d));
        const TestSetScore& s = d.score;
        std::printf("%s: detected %.3f [%.3f, %.3f], false %.4f, %d false detections (%zu objects, %zu features)\n",
                    dbs[i].c_str(), s.detected.mean, s.detected.lo, s.detected.hi, s.falseRate, s.falseDetections,
                    d.objects, d.features);
        if (csv)
            for (const auto& o : s.perObject)
                *csv << '"' << dbs[i] << "\",\"" << o.object << "\"," << o.features << ',' << o.matchedRight << ','
                     << o.matchedWrong << ',' << (o.features ? double(o.matchedRight) / o.features : 0.0) << ','
                     << o.images << ',' << o.detectedIn << '\n';
    }
    writeJson({{"testset", testsetPath}, {"test_images", frames.size()}, {"databases", results}}, jsonPath);
    return 0;
}

}  // namespace heft::app
