#include "core/recog/object_model.h"

#include "core/recog/nearest_points.h"
#include "core/recog/rigid_ransac.h"

#include <opencv2/core.hpp>

#include <cmath>
#include <map>
#include <random>
#include <set>

namespace heft {

namespace {

struct ModelPoint {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    int sightings = 0;
    Eigen::Vector3d mean() const { return sum / double(sightings); }
};

// One object's growing model: its points (by point id) and the descriptors of the rows in it.
class Model {
public:
    Model(db::ObjectFeatureSet& set, const ObjectModelParams& params) : set_(set), params_(params) {}

    // Each row's model point by descriptor: the nearest row of the model and the nearest of another
    // point, Lowe's ratio between them; -1 where none passes.
    std::vector<int64_t> descriptorMatches(const std::vector<size_t>& rows) const {
        std::vector<int64_t> out(rows.size(), -1);
        if (rows_.empty() || set_.descriptors.rows != int(set_.positions_m.size())) return out;
        cv::Mat query(int(rows.size()), set_.descriptors.cols, CV_32F);
        for (size_t k = 0; k < rows.size(); ++k) set_.descriptors.row(int(rows[k])).copyTo(query.row(int(k)));
        cv::Mat dist;
        cv::batchDistance(query, descriptors_, dist, CV_32F, cv::noArray(), cv::NORM_L2);
        const double maxDistance = params_.max_distance > 0 ? params_.max_distance : 1e30;
        for (size_t k = 0; k < rows.size(); ++k) {
            const float* d = dist.ptr<float>(int(k));
            NearestOfAnotherPoint n;
            for (size_t j = 0; j < rows_.size(); ++j) n.offer(d[j], set_.pointOf[rows_[j]]);
            if (n.passes(params_.ratio, maxDistance)) out[k] = n.point;
        }
        return out;
    }

    bool has(int64_t point) const { return points_.count(point) > 0; }
    const std::vector<size_t>& rows() const { return rows_; }
    Eigen::Vector3d position(int64_t point) const { return points_.at(point).mean(); }

    void add(size_t row, int64_t point, const Eigen::Vector3d& position) {
        auto& m = points_[point];
        m.sum += position, ++m.sightings;
        rows_.push_back(row);
        descriptors_.push_back(set_.descriptors.row(int(row)));
    }

private:
    db::ObjectFeatureSet& set_;
    const ObjectModelParams& params_;
    std::map<int64_t, ModelPoint> points_;
    std::vector<size_t> rows_;
    cv::Mat descriptors_;
};

double rotationDeg(const Eigen::Isometry3d& T) {
    return Eigen::AngleAxisd(T.linear()).angle() * 180.0 / M_PI;
}

constexpr int kIterations = 300;
using SnapshotRows = std::map<int64_t, std::vector<size_t>>;  // snapshot (in id order: as taken) -> rows

// One grasp's snapshots placed in its gripper's frame by the arm's poses, each refined by a rigid
// fit to the model its predecessors built (see the header). Rewrites their rows (position, point,
// snapshotOf = view) and adds them to `model`.
void placeGrasp(db::ObjectFeatureSet& set, const ObjectModelParams& params, const SnapshotRows& snapshots, int64_t view,
                Model& model, ObjectModelReport& report, std::mt19937& rng, int64_t& freshPoint) {
    for (const auto& [snapshot, r] : snapshots) {
        Eigen::Isometry3d T = set.cameraFromGripperOf.at(snapshot).inverse();
        std::vector<Eigen::Vector3d> q(r.size());
        for (size_t k = 0; k < r.size(); ++k) q[k] = T * set.positions_m[r[k]].cast<double>();
        // Correspondences with the model: shared trajectories first, then descriptors.
        std::vector<int64_t> byDescriptor = model.descriptorMatches(r);
        std::vector<std::pair<size_t, int64_t>> pairs;  // (index into r, model point)
        for (size_t k = 0; k < r.size(); ++k) {
            if (model.has(set.pointOf[r[k]])) pairs.emplace_back(k, set.pointOf[r[k]]);
            else if (byDescriptor[k] >= 0) pairs.emplace_back(k, byDescriptor[k]);
        }
        if (int(pairs.size()) >= params.min_shared) {
            Eigen::Matrix3Xd p(3, long(pairs.size())), m(3, long(pairs.size()));
            for (size_t k = 0; k < pairs.size(); ++k) {
                p.col(long(k)) = q[pairs[k].first];
                m.col(long(k)) = model.position(pairs[k].second);
            }
            // The arm's pose stands unless the fit explains the shared points clearly better:
            // fitted to noisy points within the tolerance, a rigid fit turns a snapshot by
            // degrees (8 degrees move a point 6 cm from the centre by 8 mm) for a residual a
            // little smaller, and a chain of such corrections bends the model where the
            // arm's pose was right. A slip moves every shared point alike: the fit removes it.
            RigidFit fit;
            auto rms = [&](const Eigen::Isometry3d& X, const std::vector<long>& cols) {
                double sum = 0;
                for (long k : cols) sum += (X * p.col(k) - m.col(k)).squaredNorm();
                return std::sqrt(sum / double(std::max<size_t>(cols.size(), 1)));
            };
            int asReported = 0;
            for (long k = 0; k < p.cols(); ++k) asReported += (p.col(k) - m.col(k)).norm() <= params.tolerance_m;
            if (fitRigidRansac(p, m, params.tolerance_m, kIterations, rng, fit) &&
                int(fit.inliers.size()) >= std::max(params.min_shared, asReported) &&
                rms(fit.transform, fit.inliers) <= (1 - params.min_residual_gain) * rms(Eigen::Isometry3d::Identity(), fit.inliers) &&
                fit.transform.translation().norm() <= params.max_correction_m &&
                rotationDeg(fit.transform) <= params.max_correction_deg) {
                T = fit.transform * T;
                for (size_t k = 0; k < r.size(); ++k) q[k] = T * set.positions_m[r[k]].cast<double>();
                ++report.refined;
            }
        }
        ++report.placed;
        for (size_t k = 0; k < r.size(); ++k) {
            const size_t row = r[k];
            int64_t point = set.pointOf[row];
            const double tooFar = 3 * params.tolerance_m;
            if (model.has(point)) {
                // The same trajectory: one point, unless it now lies elsewhere (the tracker
                // followed a look-alike).
                if ((model.position(point) - q[k]).norm() > tooFar) point = freshPoint++;
            } else if (byDescriptor[k] >= 0 && (model.position(byDescriptor[k]) - q[k]).norm() <= params.tolerance_m) {
                point = byDescriptor[k];  // seen again after the trajectory was lost (a turn)
                ++report.merged;
            }
            set.pointOf.mut(row) = point;
            set.positions_m.mut(row) = q[k].cast<float>();
            set.snapshotOf.mut(row) = view;
            model.add(row, point, q[k]);
        }
    }
}

// A motion of the object in the gripper's frame too small to be a regrasp: under 10 degrees and
// two tolerances.
bool stillInGripper(const Eigen::Isometry3d& motion, double tolerance_m) {
    return Eigen::AngleAxisd(motion.linear()).angle() < 10 * M_PI / 180 && motion.translation().norm() < 2 * tolerance_m;
}

// A later grasp's model brought into the object's: the gripper held the object differently, so
// the two frames differ by an unknown rigid motion (a regrasp can turn the object any way). Its
// points are matched to the object's by descriptor (Lowe's ratio), and a rigid fit (RANSAC, no
// bound on the motion) with at least params.min_grasp_shared agreeing points carries every row
// over; a point of the grasp that agrees with the fit becomes the object's point, the others join
// as new points. Returns false, changing nothing, when no fit has that support.
bool registerGrasp(db::ObjectFeatureSet& set, const ObjectModelParams& params, const Model& grasp, int64_t view,
                   Model& object, ObjectModelReport& report, std::mt19937& rng, GraspRegistration& detail) {
    const std::vector<size_t>& rows = grasp.rows();
    std::vector<int64_t> match = object.descriptorMatches(rows);
    std::map<int64_t, int64_t> pairOf;  // the grasp's point -> the object's, one pair per point
    for (size_t k = 0; k < rows.size(); ++k)
        if (match[k] >= 0) pairOf.emplace(set.pointOf[rows[k]], match[k]);
    detail.shared = int(pairOf.size());
    if (int(pairOf.size()) < params.min_grasp_shared) return false;
    Eigen::Matrix3Xd p(3, long(pairOf.size())), m(3, long(pairOf.size()));
    std::vector<std::pair<int64_t, int64_t>> pairs(pairOf.begin(), pairOf.end());
    for (size_t k = 0; k < pairs.size(); ++k) {
        p.col(long(k)) = grasp.position(pairs[k].first);
        m.col(long(k)) = object.position(pairs[k].second);
    }
    // Many look-alike matches between faces of one object: more hypotheses than a snapshot needs.
    RigidFit fit;
    if (!fitRigidRansac(p, m, params.tolerance_m, 4 * kIterations, rng, fit)) return false;
    detail.agreeing = int(fit.inliers.size());
    if (int(fit.inliers.size()) < params.min_grasp_shared) return false;
    // Points that stay where they were in the gripper's frame across a regrasp are the gripper's
    // own (finger features the arm separation let through), since a regrasp moves the object in
    // the fingers: when the best fit is (nearly) no motion, the pairs it explains are set aside
    // and a motion is sought among the rest. No motion is kept only where none explains enough.
    if (stillInGripper(fit.transform, params.tolerance_m)) {
        std::vector<long> moved;
        for (long k = 0; k < p.cols(); ++k)
            if ((p.col(k) - m.col(k)).norm() >= params.tolerance_m) moved.push_back(k);
        RigidFit turned;
        if (int(moved.size()) >= params.min_grasp_shared) {
            Eigen::Matrix3Xd pm(3, long(moved.size())), mm(3, long(moved.size()));
            for (size_t k = 0; k < moved.size(); ++k) pm.col(long(k)) = p.col(moved[k]), mm.col(long(k)) = m.col(moved[k]);
            if (fitRigidRansac(pm, mm, params.tolerance_m, 4 * kIterations, rng, turned) &&
                int(turned.inliers.size()) >= params.min_grasp_shared && !stillInGripper(turned.transform, params.tolerance_m)) {
                for (long& k : turned.inliers) k = moved[size_t(k)];
                fit = std::move(turned);
            }
        }
    }
    // Turned a few degrees wrong, a 7 cm object's points still lie within the tolerance of their
    // partners (10 degrees move a point 3.5 cm from the centre by 6 mm), and every later detection
    // that uses this grasp's points inherits the error: the agreeing pairs are fitted again with
    // half the tolerance, kept where enough of them agree.
    {
        Eigen::Matrix3Xd pi(3, long(fit.inliers.size())), mi(3, long(fit.inliers.size()));
        for (size_t k = 0; k < fit.inliers.size(); ++k) pi.col(long(k)) = p.col(fit.inliers[k]), mi.col(long(k)) = m.col(fit.inliers[k]);
        RigidFit tight;
        if (fitRigidRansac(pi, mi, params.tolerance_m / 2, kIterations, rng, tight) &&
            int(tight.inliers.size()) >= params.min_grasp_shared) {
            std::vector<long> inliers;
            for (long k : tight.inliers) inliers.push_back(fit.inliers[size_t(k)]);
            fit.transform = tight.transform, fit.inliers = std::move(inliers);
        }
    }
    detail.agreeing = int(fit.inliers.size());
    std::map<int64_t, int64_t> joins;  // agreeing pairs only
    for (long k : fit.inliers) joins.emplace(pairs[size_t(k)].first, pairs[size_t(k)].second);
    for (size_t row : rows) {
        Eigen::Vector3d q = fit.transform * set.positions_m[row].cast<double>();
        auto j = joins.find(set.pointOf[row]);
        if (j != joins.end()) {
            set.pointOf.mut(row) = j->second;
            ++report.merged;
        }
        set.positions_m.mut(row) = q.cast<float>();
        set.snapshotOf.mut(row) = view;
        object.add(row, set.pointOf[row], q);
    }
    return true;
}

}  // namespace

std::string describeGrasps(const ObjectModelReport& report, const ObjectModelParams& params) {
    std::string out;
    int n = 1;
    for (const auto& g : report.grasps) {
        out += (out.empty() ? "" : "; ") + std::string("grasp ") + std::to_string(++n) + " (session " + std::to_string(g.grasp) + ") ";
        if (g.registered) {
            out += "registered to the grasps before it by " + std::to_string(g.agreeing) + " of its " + std::to_string(g.shared) +
                   " shared points";
        } else {
            const bool fewShared = g.shared < params.min_grasp_shared;
            out += "kept apart: " + std::to_string(fewShared ? g.shared : g.agreeing) +
                   (fewShared ? " points shared with the grasps before it" : " shared points agree on one motion") + ", " +
                   std::to_string(params.min_grasp_shared) + " needed (it is recognised as a view of its own)";
        }
    }
    return out;
}

// The one place the recognition parameters map to the model's.
ObjectModelParams::ObjectModelParams(const RecognitionParams& recog)
    : tolerance_m(recog.ransac_m / 2), ratio(recog.ratio), max_distance(recog.max_distance) {}

ObjectModelReport placeInObjectFrame(db::ObjectFeatureSet& set, const ObjectModelParams& params,
                                     std::map<int, ObjectModelReport>* perObject) {
    ObjectModelReport report;
    const size_t rows = set.positions_m.size();
    if (set.cameraFromGripperOf.empty() || rows != set.objectOf.size() || rows != set.snapshotOf.size() ||
        rows != set.pointOf.size())
        return report;
    // object -> grasp (in the order taught) -> snapshot -> its rows with a 3D position
    std::map<int, std::map<int64_t, SnapshotRows>> byObject;
    for (size_t r = 0; r < rows; ++r) {
        const int64_t snapshot = set.snapshotOf[r];
        if (!set.positions_m[r].allFinite() || !set.cameraFromGripperOf.count(snapshot)) continue;
        auto g = set.graspOf.find(snapshot);
        byObject[set.objectOf[r]][g == set.graspOf.end() ? 0 : g->second][snapshot].push_back(r);
    }
    std::mt19937 rng(2011u);
    // Ids for the points a trajectory's features split into (it jumped to another point).
    int64_t freshPoint = int64_t(1) << 62;
    for (auto& [object, grasps] : byObject) {
        // The first grasp's frame is the object's; each later grasp is placed in its own gripper
        // frame, then registered to the model of those before it.
        const int64_t view = grasps.begin()->second.begin()->first;
        ObjectModelReport mine;  // this object's share
        Model model(set, params);
        for (const auto& [grasp, snapshots] : grasps) {
            if (grasp == grasps.begin()->first) {
                placeGrasp(set, params, snapshots, view, model, mine, rng, freshPoint);
                continue;
            }
            const int64_t own = snapshots.begin()->first;
            Model graspModel(set, params);
            placeGrasp(set, params, snapshots, own, graspModel, mine, rng, freshPoint);
            GraspRegistration detail{grasp};
            detail.registered = registerGrasp(set, params, graspModel, view, model, mine, rng, detail);
            if (detail.registered) ++mine.grasps_registered;
            else ++mine.grasps_apart;  // its own view: the recognizer aligns views by shared points
            mine.grasps.push_back(detail);
        }
        report += mine;
        if (perObject) (*perObject)[object] = mine;
    }
    return report;
}

}  // namespace heft
