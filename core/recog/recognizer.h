#pragma once
// Recognition of learned objects (paper 1, section 4): scene features are matched to the object
// database with Lowe's method, each match votes for its object, and an object is detected only
// when a geometric check holds: a RANSAC rigid 3D transform from a learned view's 3D points to
// the scene's (stereo features; it is also the object's pose in the camera frame), or a RANSAC
// homography from a learned image to the scene image (plain SIFT).
//
// Lowe's second nearest is "the closest neighbour known to come from a different object" (Lowe
// 2004, 7.1): the database holds each object point many times (once per snapshot that saw it),
// so the second nearest feature overall would usually be the same point again.
#include "core/db/object_database.h"
#include "core/recog/detection.h"
#include "core/recog/feature_store.h"
#include "core/recog/hnsw_index.h"
#include "core/recog/index_file.h"
#include "core/recog/layout.h"
#include "core/recog/recognition_params.h"
#include "core/recog/verification.h"

#include <Eigen/Geometry>
#include <opencv2/core/mat.hpp>

#include <cmath>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

namespace cv::flann { class Index; }

namespace heft {

class RigidChance;

class Recognizer {
public:
    // Builds the FLANN index over every object feature once. Throws heft::Error on bad params.
    // With an index file (index_file.h) and recog.keep_index, an index stored there for these
    // features is loaded instead, and one built is stored there for the next run.
    Recognizer(db::ObjectFeatureSet features, RecognitionParams params, const IndexFile* indexFile = nullptr,
               std::string dataKey = {});
    // The recognizer of a database as it stands: opened from its feature store (feature_store.h)
    // when one was written for this state of the database and these parameters, without reading
    // the database's features; otherwise built from them, and (recog.keep_index) the store and the
    // index written for the next run. Throws heft::Error on bad params or an unreadable database.
    static std::unique_ptr<Recognizer> forDatabase(const db::ObjectDatabase& database, RecognitionParams params);
    ~Recognizer();
    Recognition recognize(const SceneFeatures& scene) const;
    const std::vector<std::string>& objectNames() const { return set_.objectNames; }
    size_t featureCount() const { return size_t(set_.descriptors.rows); }
    const db::ObjectFeatureSet& features() const { return set_; }  // as indexed (after recog.object_frame)
    const Column<float>& physicalSizes_m() const { return sizes_m_; }  // per row of features(), 0: unknown
    // How the index came to be: "built", "loaded" (from the index file), "linear" (small database:
    // an exact search, nothing to keep) or "none" (fewer than two features); which library searches
    // it: "hnswlib" or "flann" (recog.index; flann for descriptors that are not SIFT's bytes).
    const std::string& indexSource() const { return indexSource_; }
    const std::string& indexLibrary() const { return indexLibrary_; }
    // How the prepared features came to be: "loaded" (mapped from the feature store), "written"
    // (read from the database and stored for the next run), "read" (from the database, nothing
    // stored: recog.keep_index off or the folder not writable) or "given" (built from a set in memory).
    const std::string& storeSource() const { return storeSource_; }
    // Files beside the database that were there but could not be used, and why ("DB.features: its
    // keypoints section was altered; written anew"): for the operator, who may wonder at the time.
    const std::vector<std::string>& notes() const { return notes_; }
    // The region finder's parameters when the layout check can accept anything here (recog.layout
    // and pairs of learned images to know chance by); none: a photo's regions would not be used.
    std::optional<QuadParams> layoutQuads() const;

private:
    Recognizer(PreparedFeatures prepared, RecognitionParams params, const IndexFile* indexFile, std::string dataKey);
    void prepare();  // layouts, physical sizes, the object frame, descriptors as bytes
    void index(const IndexFile* indexFile);
    bool indexWithHnsw(const IndexFile* indexFile);
    // The pipelines' shared stages, in order: candidate matching, then the stereo or the image
    // path's geometry and acceptance tests (acceptance/acceptance_test.h), then the features claimed.
    struct Candidates {
        std::vector<int> nearest, loose;  // per scene feature (matchAll)
        std::vector<int> votes;           // per object: the ratio test's matches
        int tests = 0;                    // objects with recog.min_matches votes: the hypotheses tried
    };
    Candidates matchCandidates(const SceneFeatures& scene, Recognition& r) const;
    void detectStereo(const SceneFeatures& scene, const Candidates& c, Recognition& r) const;
    void detectImage(const SceneFeatures& scene, const Candidates& c, Recognition& r) const;
    void claimFeatures(const SceneFeatures& scene, const std::vector<int>& nearest, Recognition& r) const;
    // nearest: each scene feature's match by Lowe's ratio (recog.ratio), -1 none; loose: the same
    // up to recog.fit_ratio (for the rigid check's second try).
    void matchAll(const SceneFeatures& scene, std::vector<int>& nearest, std::vector<int>& loose, Recognition& r) const;
    // recog.second_look_votes: objects with some evidence and no detection, tried again with the
    // matches that are unambiguous within their learned view.
    void secondLook(const SceneFeatures& scene, const std::vector<int>& nearest, const std::vector<int>& votes, int tests,
                    Recognition& r) const;
    // Image path: every instance of one object among its remaining matches, accepted ones first.
    void detectImageInstances(const SceneFeatures& scene, const std::vector<int>& nearest, const Recognition& r,
                              Detection candidate, int tests, std::vector<Detection>& accepted,
                              std::vector<Detection>& rejected) const;
    void checkImage(const SceneFeatures& scene, const std::vector<Correspondence>& matches, int tests,
                    Detection& d) const;
    // chance: the scene's (rigid_chance.h); tests: the hypotheses tried, for the number of false alarms.
    void checkRigid(const SceneFeatures& scene, const std::vector<Correspondence>& matches, const RigidChance& chance,
                    int tests, Detection& d) const;
    void checkRigidWithLooserMatches(const SceneFeatures& scene, const std::vector<Correspondence>& matches,
                                     const std::vector<int>& nearest, const std::vector<float>& ratios,
                                     const RigidChance& chance, int tests, Detection& d) const;
    std::vector<Correspondence> objectMatches(const SceneFeatures& scene, const std::vector<int>& nearest,
                                              const Recognition& r, int object, bool needDepth) const;
    void matchTopDown(const SceneFeatures& scene, Detection& d, std::vector<int>& recognized) const;
    struct PlacedObject;
    PlacedObject placedObject(const Detection& d) const;
    void findFurtherRigidInstances(const SceneFeatures& scene, std::vector<Correspondence> remaining,
                                   const RigidChance& chance, int tests, std::vector<Detection>& detections) const;
    // recog.pose_veto: the ratio test's answers that an accepted detection of the same object contradicts, undone.
    // recog.layout: the scene's regions that no detection explains, each compared with the learned images' layouts.
    void detectByLayout(const SceneFeatures& scene, Recognition& r) const;
    void learnLayouts();
    void vetoContradictedMatches(const SceneFeatures& scene, const std::vector<int>& nearest, const Recognition& r,
                                 std::vector<uint8_t>& vetoed) const;

    std::shared_ptr<const MappedFile> mapping_;  // the feature store set_'s descriptors point into, if any
    db::ObjectFeatureSet set_;
    RecognitionParams params_;
    std::unique_ptr<cv::flann::Index> index_;
    // The graph, replaced when a search finds its file damaged (rebuildGraph): a search holds its
    // own reference, so a replacement never pulls it from under another thread.
    mutable std::mutex graphMutex_;
    mutable std::shared_ptr<const HnswIndex> hnsw_;
    std::string graphPath_, graphKey_;  // where it is kept ("" when not kept) and under what key
    HnswParams graphParams_;
    std::shared_ptr<const HnswIndex> graph() const;
    void rebuildGraph(const std::shared_ptr<const HnswIndex>& damaged, const std::string& why) const;
    cv::Mat indexed_;     // what index_ or hnsw_ searches: the objects' descriptors, then the negatives
    int indexedRows_ = 0;
    // What the descriptors are, for the index file's key: the feature store's key, or their checksum.
    std::string dataKey_;
    int objectRows_ = 0;
    std::map<int64_t, std::vector<int>> rowsOfView_;  // learned view (after recog.object_frame) -> its rows
    Column<float> sizes_m_;                           // per object row: physical size, 0 unknown
    std::string indexSource_ = "none", indexLibrary_ = "none", storeSource_ = "given";
    std::vector<std::string> notes_;
    LearnedLayouts layouts_;
};

// A recognizer for a database, rebuilt only when the database's revision changes.
class RecognizerCache {
public:
    explicit RecognizerCache(RecognitionParams params) : params_(params) {}
    const Recognizer& get(const db::ObjectDatabase& database);
    int builds() const { return builds_; }

private:
    RecognitionParams params_;
    std::unique_ptr<Recognizer> recognizer_;
    std::string path_;
    int64_t revision_ = -1;
    int builds_ = 0;
};

}  // namespace heft
