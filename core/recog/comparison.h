#pragma once
// Object databases scored on one labelled test set with the same recognizer: what `heft compare`
// writes and the window's comparison view draws, so that both show the same numbers.
#include "core/db/records.h"
#include "core/recog/recognition_params.h"
#include "core/recog/test_set.h"

#include <nlohmann/json.hpp>

#include <functional>
#include <string>
#include <vector>

namespace heft {

namespace db { class ObjectDatabase; }

// The labelled test images of a test-set database, their features extracted (unlabelled ones are
// skipped). Throws heft::Error naming the file when it holds none. `progress` may throw to cancel.
std::vector<TestFrame> loadTestSet(const std::string& path, const SiftParams& sift, const StereoParams& stereo,
                                   const std::function<void(size_t done, size_t total)>& progress = {});

struct DatabaseScore {
    std::string path;
    size_t objects = 0, features = 0;
    TestSetScore score;                  // everything the database holds
    std::vector<TestSetScore> bySnapshots;  // [k - 1]: each object's first k snapshots (Figure 8's curve)
    std::vector<std::string> trainingImages;  // test images that are one of the database's own snapshots
};

// The test images of the test set whose left image is one of the database's own snapshot images
// (compared at half their size: under 0.2% of the pixels differ by more than 24 grey levels): a
// database scored on what it was taught from scores too well, so both front ends warn of it.
// `images`: the test set's (testImages(true)); the unlabelled ones are not scored, so not checked.
std::vector<std::string> testImagesTaughtFrom(const db::ObjectDatabase& database, const std::vector<db::TestImage>& images);

// Scores the database; with curve, also after each number of snapshots up to its largest.
// `step` is called after each scoring (1 + the curve's points in all); it may throw to cancel.
DatabaseScore scoreDatabase(const db::ObjectDatabase& database, const std::vector<TestFrame>& frames,
                            const RecognitionParams& params, bool curve,
                            const std::function<void(size_t done, size_t total)>& step = {});

nlohmann::json scoreJson(const TestSetScore& score);
// {"path", "objects", "database_features", ...scoreJson, "by_snapshots": [{"snapshots", "detected", "ci95", "false"}],
//  "training_images_in_test_set": [names]}
nlohmann::json databaseScoreJson(const DatabaseScore& s);

}  // namespace heft
