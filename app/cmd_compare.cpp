// heft compare: two (or more) object databases scored with the same recognizer on one labelled
// test set, side by side (the numbers the GUI's comparison view draws).
#include "app/command_args.h"
#include "app/commands.h"
#include "app/common.h"
#include "app/json_file.h"
#include "core/db/object_database.h"
#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/recog/comparison.h"
#include "core/recog/recognizer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <optional>

namespace heft::app {

namespace {

// Every scene feature of every test image, for each database: what the labels say it is, its
// nearest database feature and the recognizer's answers (for finding where recognition fails).
void writeMatchesCsv(std::ostream& out, const std::vector<std::string>& names,
                     const std::vector<std::unique_ptr<db::ObjectDatabase>>& dbs, const std::vector<TestFrame>& frames,
                     const RecognitionParams& params) {
    out << "database,image,feature,x_px,y_px,z_m,truth,on_arm,object_distance_px,nearest_object,nearest_view,"
           "nearest_distance,nearest_ratio,size_m,nearest_size_m,ratio_match,inlier_of,recognized\n";
    for (size_t d = 0; d < dbs.size(); ++d) {
        Recognizer rec(dbs[d]->objectFeatures(), params);
        const auto& set = rec.features();
        auto name = [&](int object) { return object >= 0 ? rec.objectNames()[size_t(object)] : std::string(); };
        for (const auto& f : frames) {
            Recognition r = rec.recognize(f.scene);
            for (size_t i = 0; i < f.truthObject.size(); ++i) {
                int row = r.nearestRow[i];
                float z = f.scene.positions_m.empty() ? NAN : f.scene.positions_m[i].z();
                out << '"' << names[d] << "\",\"" << f.name << "\"," << i << ',' << f.scene.points[i].x << ','
                    << f.scene.points[i].y << ',' << z << ",\"" << f.truthObject[i] << "\"," << int(f.onArm[i]) << ','
                    << f.objectDistance_px[i] << ",\"" << (row >= 0 ? name(set.objectOf[size_t(row)]) : "") << "\","
                    << (row >= 0 ? set.snapshotOf[size_t(row)] : -1) << ',' << r.nearestDistance[i] << ','
                    << r.nearestRatio[i] << ',' << (f.scene.sizes_m.empty() ? 0.f : f.scene.sizes_m[i]) << ','
                    << (row >= 0 ? rec.physicalSizes_m()[size_t(row)] : 0.f) << ",\"" << name(r.matchedObject[i]) << "\",\"" << name(r.confirmedObject[i])
                    << "\",\"" << name(r.recognizedObject[i]) << "\"\n";
            }
        }
    }
}

}  // namespace

int runCompare(int argc, char** argv) {
    Args args = argsFor("compare", argc, argv);
    hw::Settings settings;
    applySettings(settings, args);
    std::vector<std::string> dbs = args.getAll("db");
    if (dbs.size() < 2) throw Error("heft compare needs two databases: --db A --db B");
    std::string testsetPath = args.require("testset");
    std::string jsonPath = args.require("json");
    // Open everything first: a bad file is reported before any work is done.
    std::vector<std::unique_ptr<db::ObjectDatabase>> open;
    for (auto& p : dbs) {
        open.push_back(std::make_unique<db::ObjectDatabase>(p, db::ObjectDatabase::Access::ReadOnly));
        p = open.back()->path();  // a server's URI as messages name it
    }
    std::optional<AtomicTextFile> csv, matches;  // paths checked before the work, written whole after it
    if (args.has("csv")) {
        csv.emplace(args.require("csv"));
        csv->stream() << "database,object,features,matched_right,matched_wrong,detected_fraction,images,detected_in\n";
    }
    if (args.has("matches")) matches.emplace(args.require("matches"));
    std::vector<TestFrame> frames = loadTestSet(testsetPath, settings.sift, settings.stereo, [](size_t done, size_t total) {
        progress("compare: test image " + std::to_string(done) + "/" + std::to_string(total));
    });
    progressDone();
    const std::vector<db::TestImage> testImages = db::ObjectDatabase(testsetPath, db::ObjectDatabase::Access::ReadOnly).testImages(true);

    nlohmann::json results = nlohmann::json::array();
    for (size_t i = 0; i < open.size(); ++i) {
        DatabaseScore d = scoreDatabase(*open[i], frames, settings.recog, args.has("curve"));
        d.path = dbs[i];
        d.trainingImages = testImagesTaughtFrom(*open[i], testImages);
        if (!d.trainingImages.empty())
            std::fprintf(stderr, "heft compare: warning: %zu test image(s) of %s are snapshots %s was taught from (first: %s): "
                                 "its score is optimistic\n",
                         d.trainingImages.size(), testsetPath.c_str(), dbs[i].c_str(), d.trainingImages.front().c_str());
        results.push_back(databaseScoreJson(d));
        const TestSetScore& s = d.score;
        std::printf("%s: detected %.3f [%.3f, %.3f], false %.4f, %d false detections (%zu objects, %zu features)\n",
                    dbs[i].c_str(), s.detected.mean, s.detected.lo, s.detected.hi, s.falseRate, s.falseDetections,
                    d.objects, d.features);
        if (csv)
            for (const auto& o : s.perObject)
                csv->stream() << '"' << dbs[i] << "\",\"" << o.object << "\"," << o.features << ',' << o.matchedRight << ','
                     << o.matchedWrong << ',' << (o.features ? double(o.matchedRight) / o.features : 0.0) << ','
                     << o.images << ',' << o.detectedIn << '\n';
    }
    if (matches) writeMatchesCsv(matches->stream(), dbs, open, frames, settings.recog);
    if (csv) csv->commit();
    if (matches) matches->commit();
    writeJson({{"testset", testsetPath}, {"test_images", frames.size()}, {"databases", results}}, jsonPath);
    return 0;
}

}  // namespace heft::app
