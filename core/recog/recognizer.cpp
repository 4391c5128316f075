#include "core/recog/recognizer.h"

#include "core/error.h"
#include "core/recog/acceptance/acceptance_test.h"
#include "core/recog/arbitration.h"
#include "core/recog/feature_size.h"
#include "core/recog/feature_store.h"
#include "core/recog/hnsw_index.h"
#include "core/recog/object_frame.h"
#include "core/recog/object_model.h"
#include "core/recog/pair_distances.h"
#include "core/recog/pose_refine.h"
#include "core/recog/rigid_chance.h"
#include "core/recog/rigid_ransac.h"
#include "core/teach/descriptor.h"
#include "core/parallel_tasks.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/hal/hal.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <Eigen/Geometry>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <map>
#include <numeric>
#include <random>
#include <set>

namespace heft {

void RecognitionParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_RECOG_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void RecognitionParams::validate() const {
    const std::string prefix = "recog.";
    HEFT_RECOG_PARAMS(HEFT_PARAM_CHECK)
}

namespace {

// Fewer queries than this per block are not worth a task of their own.
constexpr int kQueriesPerBlock = 64;

double msSince(std::chrono::steady_clock::time_point t0) {
    return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
}

// Below this many features an exact linear search is as fast as the KD-trees.
constexpr int kLinearBelow = 4000;
constexpr uint64_t kIndexSeed = 0x5eed2011u;  // any fixed value: the KD-trees of one database are always the same

}  // namespace

Recognizer::Recognizer(db::ObjectFeatureSet features, RecognitionParams params, const IndexFile* indexFile, std::string dataKey)
    : set_(std::move(features)), params_(params), dataKey_(std::move(dataKey)) {
    params_.validate();
    if (set_.descriptors.rows > 0 && set_.descriptors.cols != kSiftDescriptorSize)
        throw Error("the object database's descriptors have " + std::to_string(set_.descriptors.cols) +
                    " values; Heft uses " + std::to_string(kSiftDescriptorSize));
    prepare();
    index(indexFile);
}

Recognizer::Recognizer(PreparedFeatures prepared, RecognitionParams params, const IndexFile* indexFile, std::string dataKey)
    : mapping_(std::move(prepared.mapping)), set_(std::move(prepared.set)), params_(params), dataKey_(std::move(dataKey)) {
    params_.validate();
    sizes_m_ = std::move(prepared.sizes_m);
    layouts_ = std::move(prepared.layouts);
    storeSource_ = "loaded";
    index(indexFile);
}

namespace {

// SIFT's descriptors are whole numbers in [0, 255] (OpenCV rounds them): kept as such, a quarter
// of the memory, and each value the same when read back as float.
cv::Mat asBytesWhenWhole(const cv::Mat& m) {
    if (m.empty() || m.type() != CV_32F) return m;
    for (int r = 0; r < m.rows; ++r) {
        const float* p = m.ptr<float>(r);
        for (int c = 0; c < m.cols; ++c)
            if (!(p[c] >= 0 && p[c] <= 255 && p[c] == std::floor(p[c]))) return m;
    }
    cv::Mat bytes;
    m.convertTo(bytes, CV_8U);
    return bytes;
}

// The key a feature store is written and opened under: the database's state and the parameters
// that shape the preparation (the object frame's, the layouts', the arm's negatives).
std::string storeKey(const db::ObjectDatabase::Identity& id, const RecognitionParams& p) {
    char text[512];
    std::snprintf(text, sizeof text,
                  "database %s revision %lld snapshots<=%lld features<=%lld | object_frame %d layout %d arm_negatives %d "
                  "ransac_m %.17g ratio %.17g max_distance %.17g",
                  id.id.c_str(), static_cast<long long>(id.revision), static_cast<long long>(id.lastSnapshot),
                  static_cast<long long>(id.lastFeature), int(p.object_frame), int(p.layout), int(p.arm_negatives),
                  p.ransac_m, p.ratio, p.max_distance);
    return text;
}

}  // namespace

std::unique_ptr<Recognizer> Recognizer::forDatabase(const db::ObjectDatabase& database, RecognitionParams params) {
    params.validate();
    // The identity before the features: a change committed in between makes the store stale
    // (rebuilt next time), never a store that passes for a state it does not hold.
    const db::ObjectDatabase::Identity identity = database.identity();
    const IndexFile indexFile = indexFileBeside(database.path(), identity.revision);
    const std::string storePath = featureStorePath(database.path()), key = storeKey(identity, params);
    std::string problem;
    if (params.keep_index) {
        PreparedFeatures prepared;
        if (openFeatureStore(storePath, key, prepared, &problem))
            return std::unique_ptr<Recognizer>(new Recognizer(std::move(prepared), params, &indexFile, key));
    }
    auto recognizer = std::make_unique<Recognizer>(database.objectFeatures(), params, &indexFile, key);
    if (params.keep_index && problem != "absent" && problem != "stale")
        recognizer->notes_.push_back(storePath + ": " + problem + "; written anew");
    recognizer->storeSource_ = params.keep_index && writeFeatureStore(storePath, key, recognizer->set_, recognizer->sizes_m_,
                                                                    recognizer->layouts_)
                                   ? "written"
                                   : "read";
    return recognizer;
}

void Recognizer::prepare() {
    if (params_.layout) learnLayouts();
    set_.pictureOf.clear();  // the layouts are all that is needed of them
    sizes_m_ = physicalSizes(set_);
    if (set_.descriptors.rows >= 2 && params_.object_frame) {
        // Snapshots with the gripper's pose go into the held object's frame (one all-aspect model);
        // the others are aligned to it, or to each other, by the points they share.
        placeInObjectFrame(set_, ObjectModelParams::from(params_));
        alignSnapshotsPerObject(set_, ObjectFrameParams(params_));
    }
    set_.descriptors = asBytesWhenWhole(set_.descriptors);
    set_.negatives = asBytesWhenWhole(set_.negatives);
}

// The hnswlib graph over the descriptors as bytes, loaded from beside the database when it was
// built over these, else built (and kept). False when it cannot serve: the descriptors are not bytes.
bool Recognizer::indexWithHnsw(const IndexFile* indexFile) {
    const bool negatives = params_.arm_negatives && set_.negatives.rows > 0 && set_.negatives.cols == set_.descriptors.cols;
    if (set_.descriptors.type() != CV_8U || (negatives && set_.negatives.type() != CV_8U)) return false;
    if (negatives) cv::vconcat(set_.descriptors, set_.negatives, indexed_);
    else indexed_ = set_.descriptors;  // the store's own bytes: nothing copied
    const HnswParams hp{params_.hnsw_m, params_.hnsw_ef_construction, std::max(params_.hnsw_ef, params_.neighbours)};
    const bool keep = indexFile && params_.keep_index;
    const std::string path = keep ? indexFile->beside(".hnsw") : "";
    const std::string key = (dataKey_.empty() ? "descriptors " + std::to_string(checksumOf(indexed_)) : dataKey_) +
                            " | rows " + std::to_string(indexed_.rows) + " negatives " + std::to_string(int(negatives));
    std::string problem;
    graphPath_ = path, graphKey_ = key, graphParams_ = hp;
    if (keep) hnsw_ = HnswIndex::load(path, key, indexed_.rows, hp, &problem);
    if (keep && !hnsw_ && problem != "absent" && problem != "stale") notes_.push_back(path + ": " + problem + "; built anew");
    indexSource_ = hnsw_ ? "loaded" : "built";
    if (!hnsw_) {
        auto built = HnswIndex::build(indexed_, hp);
        if (keep) built->save(path, key);
        hnsw_ = std::move(built);
    }
    indexLibrary_ = "hnswlib";
    return true;
}

void Recognizer::index(const IndexFile* indexFile) {
    if (set_.descriptors.rows < 2) return;
    // Rows [0, objectRows_) are the objects', the rest the negatives (the arm's).
    objectRows_ = set_.descriptors.rows;
    for (int r = 0; r < objectRows_; ++r) rowsOfView_[set_.snapshotOf[size_t(r)]].push_back(r);
    const bool negatives = params_.arm_negatives && set_.negatives.rows > 0 && set_.negatives.cols == set_.descriptors.cols;
    indexedRows_ = objectRows_ + (negatives ? set_.negatives.rows : 0);
    if (indexedRows_ >= kLinearBelow && params_.index == "hnsw" && indexWithHnsw(indexFile)) return;
    // FLANN searches floats.
    indexLibrary_ = "flann";
    indexed_.create(indexedRows_, set_.descriptors.cols, CV_32F);
    set_.descriptors.convertTo(indexed_.rowRange(0, objectRows_), CV_32F);
    if (negatives) set_.negatives.convertTo(indexed_.rowRange(objectRows_, indexed_.rows), CV_32F);
    if (indexed_.rows < kLinearBelow) {
        index_ = std::make_unique<cv::flann::Index>(indexed_, cv::flann::LinearIndexParams());
        indexSource_ = "linear";
        return;
    }
    const bool keep = indexFile && params_.keep_index;
    IndexKey key;
    if (keep) {
        key = {indexFile->revision, indexed_.rows, indexed_.cols, checksumOf(indexed_), params_.kd_trees, kIndexSeed};
        index_ = loadIndexFile(*indexFile, key, indexed_);
    }
    if (index_) {
        indexSource_ = "loaded";
    } else {
        // The randomised KD-trees draw from OpenCV's thread-wide RNG, whose state depends on all
        // that ran before in the thread: the same database must give the same trees (and so the
        // same approximate neighbours) in `heft experiment fig8` and in `heft compare` on its
        // stored files. A fixed seed for the build, and the caller's RNG state given back.
        cv::RNG caller = cv::theRNG();
        cv::theRNG() = cv::RNG(kIndexSeed);
        index_ = std::make_unique<cv::flann::Index>(indexed_, cv::flann::KDTreeIndexParams(params_.kd_trees));
        cv::theRNG() = caller;
        indexSource_ = "built";
        if (keep) saveIndexFile(*index_, *indexFile, key);
    }
}

std::shared_ptr<const HnswIndex> Recognizer::graph() const {
    std::lock_guard lock(graphMutex_);
    return hnsw_;
}

// A graph file is checked on open but for its bottom layer, which its searches check where they
// go: one that meets a damaged link is built anew from the descriptors (and kept in place of the
// file), once, by the first search to meet it; the others wait and use the new one.
void Recognizer::rebuildGraph(const std::shared_ptr<const HnswIndex>& damaged, const std::string& why) const {
    std::lock_guard lock(graphMutex_);
    if (hnsw_ != damaged) return;  // another search rebuilt it already
    std::fprintf(stderr, "heft: %s; building the search graph anew\n", why.c_str());
    auto built = HnswIndex::build(indexed_, graphParams_);
    if (!graphPath_.empty()) built->save(graphPath_, graphKey_);
    hnsw_ = std::move(built);
}

Recognizer::~Recognizer() = default;

void Recognizer::matchAll(const SceneFeatures& scene, std::vector<int>& nearest, std::vector<int>& loose,
                          Recognition& r) const {
    int n = scene.descriptors.rows;
    nearest.assign(size_t(n), -1);
    loose.assign(size_t(n), -1);
    r.nearestRow.assign(size_t(n), -1);
    r.nearestDistance.assign(size_t(n), INFINITY);
    r.nearestRatio.assign(size_t(n), 1.f);
    const std::shared_ptr<const HnswIndex> graph = this->graph();
    if ((!index_ && !graph) || n == 0) return;
    int k = std::min(params_.neighbours, indexedRows_);
    cv::Mat idx(n, k, CV_32S), dist(n, k, CV_32F);
    // Queries are independent and the index is only read: blocks of them on the cores, each
    // writing its own rows (the same neighbours as one call, in a fraction of the time).
    const int blocks = std::clamp(n / kQueriesPerBlock, 1, std::max(1, cv::getNumThreads()));
    auto search = [&](const HnswIndex* g) {
        runTasks(blocks, [&](int b) {
            const int r0 = n * b / blocks, r1 = n * (b + 1) / blocks;
            cv::Mat idxPart = idx.rowRange(r0, r1), distPart = dist.rowRange(r0, r1);
            if (g) g->knn(scene.descriptors.rowRange(r0, r1), k, idxPart, distPart);
            else index_->knnSearch(scene.descriptors.rowRange(r0, r1), idxPart, distPart, k, cv::flann::SearchParams(params_.checks));
        });
    };
    try {
        search(graph.get());
    } catch (const HnswIndex::Damaged& e) {
        rebuildGraph(graph, e.what());
        search(this->graph().get());
    }
    // Lowe's second nearest: of another object (his 7.1), or of another physical point (strict);
    // with one object only the latter exists.
    bool byPoint = params_.second_nearest == "point" || set_.objectNames.size() < 2;
    const bool sizes = params_.size_check != "off" && scene.sizes_m.size() == size_t(n);
    const float maxLogSize = float(std::log(params_.size_tolerance));
    // A database feature whose physical size differs from the scene feature's is another thing.
    auto sizeDisagrees = [&](int i, int row) {
        if (!sizes || row < 0 || row >= objectRows_) return false;
        float a = scene.sizes_m[size_t(i)], b = sizes_m_[size_t(row)];
        return a > 0 && b > 0 && std::abs(std::log(a / b)) > maxLogSize;
    };
    const bool filterCandidates = params_.size_check == "candidates";
    for (int i = 0; i < n; ++i) {
        const int* id = idx.ptr<int>(i);
        const float* d2 = dist.ptr<float>(i);  // squared L2
        int at = 0;
        if (filterCandidates)
            while (at < k && id[at] >= 0 && sizeDisagrees(i, id[at])) ++at;
        if (at >= k) continue;
        int first = id[at];
        if (first < 0 || first >= objectRows_) continue;  // nearest to nothing, or to the arm
        float second = d2[k - 1];  // a lower bound when no other object is among the k: conservative
        int seen[8], othersSeen = 0;  // recog.ratio_rank: the rank-th other object's nearest
        for (int j = at + 1; j < k; ++j) {
            int c = id[j];
            if (c < 0) break;
            if (filterCandidates && sizeDisagrees(i, c)) continue;
            bool other = c >= objectRows_ ||
                         (byPoint ? set_.pointOf[size_t(c)] != set_.pointOf[size_t(first)]
                                  : set_.objectOf[size_t(c)] != set_.objectOf[size_t(first)]);
            if (!other) continue;
            const int otherObject = c >= objectRows_ ? -1 : set_.objectOf[size_t(c)];
            if (!byPoint && otherObject >= 0 && std::find(seen, seen + othersSeen, otherObject) != seen + othersSeen) continue;
            if (othersSeen < 8) seen[othersSeen] = otherObject;
            ++othersSeen;
            if (byPoint || otherObject == -1 || othersSeen >= params_.ratio_rank) {
                second = d2[j];
                break;
            }
        }
        double best = std::sqrt(double(d2[at]));
        double ratio = second > 0 ? best / std::sqrt(double(second)) : 1.0;
        r.nearestRow[size_t(i)] = first, r.nearestDistance[size_t(i)] = float(best), r.nearestRatio[size_t(i)] = float(ratio);
        if (ratio >= std::max(params_.ratio, params_.fit_ratio)) continue;
        if (params_.max_distance > 0 && best > params_.max_distance) continue;
        if (sizeDisagrees(i, first)) continue;
        if (ratio < params_.ratio) nearest[size_t(i)] = first, loose[size_t(i)] = first;
        else if (best <= params_.fit_distance) loose[size_t(i)] = first;
    }
}

// The ratio test's matches to one object, one per scene location and model location.
std::vector<Correspondence> Recognizer::objectMatches(const SceneFeatures& scene, const std::vector<int>& nearest,
                                                      const Recognition& r, int object, bool needDepth) const {
    std::vector<Correspondence> all;
    for (size_t i = 0; i < nearest.size(); ++i) {
        const int row = nearest[i];
        if (row < 0 || set_.objectOf[size_t(row)] != object) continue;
        if (needDepth && !(std::isfinite(set_.positions_m[size_t(row)].z()) && std::isfinite(scene.positions_m[i].z())))
            continue;
        all.push_back({int(i), row, r.nearestDistance[i]});
    }
    return params_.one_to_one ? oneToOne(std::move(all), scene.points, set_.keypoints, set_.snapshotOf, needDepth) : all;
}

// The first stage of both pipelines: each scene feature's match by the ratio test, the votes per
// object, and the hypotheses the scene is tried for (multiple testing: every object with enough
// matches is one).
Recognizer::Candidates Recognizer::matchCandidates(const SceneFeatures& scene, Recognition& r) const {
    Candidates c;
    matchAll(scene, c.nearest, c.loose, r);
    r.matchedObject.assign(c.nearest.size(), -1);
    r.confirmedObject.assign(c.nearest.size(), -1);
    c.votes.assign(set_.objectNames.size(), 0);
    for (size_t i = 0; i < c.nearest.size(); ++i)
        if (c.nearest[i] >= 0) r.matchedObject[i] = set_.objectOf[size_t(c.nearest[i])], ++c.votes[size_t(r.matchedObject[i])];
    for (int v : c.votes) c.tests += v >= params_.min_matches;
    return c;
}

namespace {
std::string tooFewMatches(int votes, int need) {
    return "too few matches (" + std::to_string(votes) + " < " + std::to_string(need) + ")";
}
}  // namespace

// The stereo pipeline: per candidate object a rigid transform (with the looser matches when the
// sure ones cannot fit one), its acceptance tests, then further instances.
void Recognizer::detectStereo(const SceneFeatures& scene, const Candidates& c, Recognition& r) const {
    const bool looser = params_.fit_ratio > params_.ratio;
    // The scene's chances for the rigid check's false alarms, once per frame and only when needed.
    std::optional<RigidChance> chance;
    if (std::any_of(c.votes.begin(), c.votes.end(), [&](int v) { return v >= std::min(params_.min_matches, params_.min_ratio_inliers); }))
        chance.emplace(scene.positions_m, params_.ransac_m);
    for (size_t o = 0; o < c.votes.size(); ++o) {
        if (c.votes[o] == 0) continue;
        Detection d;
        d.object = set_.objectNames[o], d.objectIndex = int(o), d.matches = c.votes[o];
        if (c.votes[o] >= params_.min_matches) checkRigid(scene, objectMatches(scene, c.nearest, r, int(o), true), *chance, c.tests, d);
        else reject(d, kStageMatches, tooFewMatches(c.votes[o], params_.min_matches));
        if (!d.rejectedBecause.empty() && looser && c.votes[o] >= params_.min_ratio_inliers)
            checkRigidWithLooserMatches(scene, objectMatches(scene, c.loose, r, int(o), true), c.nearest, r.nearestRatio, *chance,
                                        c.tests, d);
        if (!d.rejectedBecause.empty()) {
            r.rejected.push_back(std::move(d));
            continue;
        }
        r.detections.push_back(std::move(d));
        findFurtherRigidInstances(scene, objectMatches(scene, c.nearest, r, int(o), true), *chance, c.tests, r.detections);
    }
}

// The image pipeline: per candidate object its instances by homography and acceptance tests, the
// second look, arbitration between detections that claim one region, then the layout check.
void Recognizer::detectImage(const SceneFeatures& scene, const Candidates& c, Recognition& r) const {
    for (size_t o = 0; o < c.votes.size(); ++o) {
        if (c.votes[o] == 0) continue;
        Detection d;
        d.object = set_.objectNames[o], d.objectIndex = int(o), d.matches = c.votes[o];
        if (c.votes[o] < params_.min_matches) {
            reject(d, kStageMatches, tooFewMatches(c.votes[o], params_.min_matches));
            r.rejected.push_back(std::move(d));
        } else {
            detectImageInstances(scene, c.nearest, r, std::move(d), c.tests, r.detections, r.rejected);
        }
    }
    if (params_.second_look_votes > 0) secondLook(scene, c.nearest, c.votes, c.tests, r);
    arbitrate(r.detections, r.rejected, params_.max_overlap);
    if (params_.layout) detectByLayout(scene, r);
}

// The last stage of both: the best detection claims its features first (its inliers, then what
// top-down matching finds where its pose puts the object's points); elsewhere the ratio test's
// answer stands, unless an accepted pose of its object contradicts it.
void Recognizer::claimFeatures(const SceneFeatures& scene, const std::vector<int>& nearest, Recognition& r) const {
    for (const auto& d : r.detections)
        for (int i : d.inlierFeatures) r.confirmedObject[size_t(i)] = d.objectIndex;
    auto byInliers = [](const Detection& a, const Detection& b) { return a.inliers != b.inliers ? a.inliers > b.inliers : a.matches > b.matches; };
    std::sort(r.detections.begin(), r.detections.end(), byInliers);
    std::sort(r.rejected.begin(), r.rejected.end(), byInliers);
    r.recognizedObject.assign(nearest.size(), -1);
    for (auto& d : r.detections) {
        for (int i : d.inlierFeatures)
            if (r.recognizedObject[size_t(i)] < 0) r.recognizedObject[size_t(i)] = d.objectIndex;
        if (params_.top_down) matchTopDown(scene, d, r.recognizedObject);
    }
    std::vector<uint8_t> vetoed(nearest.size(), 0);
    if (params_.pose_veto) vetoContradictedMatches(scene, nearest, r, vetoed);
    for (size_t i = 0; i < nearest.size(); ++i)
        if (r.recognizedObject[i] < 0 && !vetoed[i]) r.recognizedObject[i] = r.matchedObject[i];
}

Recognition Recognizer::recognize(const SceneFeatures& scene) const {
    if (scene.descriptors.rows != int(scene.points.size()))
        throw Error("recognition: descriptors and points differ in number");
    const bool stereo = !scene.positions_m.empty();
    if (stereo && scene.positions_m.size() != scene.points.size())
        throw Error("recognition: 3D positions and points differ in number");
    Recognition r;
    auto t0 = std::chrono::steady_clock::now();
    const Candidates c = matchCandidates(scene, r);
    r.match_ms = msSince(t0);
    auto t1 = std::chrono::steady_clock::now();
    if (stereo) detectStereo(scene, c, r);
    else detectImage(scene, c, r);
    claimFeatures(scene, c.nearest, r);
    r.geometry_ms = msSince(t1);
    return r;
}

const Recognizer& RecognizerCache::get(const db::ObjectDatabase& database) {
    int64_t revision = database.revision();
    if (!recognizer_ || path_ != database.path() || revision != revision_) {
        recognizer_ = Recognizer::forDatabase(database, params_);
        path_ = database.path(), revision_ = revision;
        ++builds_;
    }
    return *recognizer_;
}

}  // namespace heft
