#include "core/recog/object_frame.h"

#include "core/recog/nearest_points.h"
#include "core/recog/rigid_ransac.h"

#include <opencv2/core.hpp>

#include <map>
#include <random>
#include <set>

namespace heft {

int alignSnapshotsPerObject(db::ObjectFeatureSet& set, const ObjectFrameParams& params) {
    const size_t rows = set.positions_m.size();
    if (rows != set.objectOf.size() || rows != set.snapshotOf.size() || rows != set.pointOf.size()) return 0;
    // object -> snapshot -> rows with a 3D position
    std::map<int, std::map<int64_t, std::vector<size_t>>> byObject;
    for (size_t r = 0; r < rows; ++r)
        if (set.positions_m[r].allFinite()) byObject[set.objectOf[r]][set.snapshotOf[r]].push_back(r);
    constexpr int kIterations = 300;  // few shared points: ample
    const double maxDistance = params.max_distance > 0 ? params.max_distance : 1e30;
    std::mt19937 rng(2011u);
    int merged = 0;
    for (auto& [object, snapshots] : byObject) {
        if (snapshots.size() < 2) continue;
        int64_t ref = snapshots.begin()->first;
        for (const auto& [s, r] : snapshots)
            if (r.size() > snapshots[ref].size()) ref = s;
        std::map<int64_t, std::pair<Eigen::Vector3d, int>> model;  // point -> sum of aligned sightings, count
        // Sightings of points the model already has count only where they agree with the fit.
        auto addToModel = [&](const std::vector<size_t>& r, const Eigen::Isometry3d& T, const std::set<int64_t>& outliers) {
            for (size_t i : r) {
                if (outliers.count(set.pointOf[i])) continue;
                auto& m = model[set.pointOf[i]];
                if (m.second == 0) m.first.setZero();
                m.first += T * set.positions_m[i].cast<double>(), ++m.second;
            }
        };
        std::map<int64_t, Eigen::Isometry3d> pose{{ref, Eigen::Isometry3d::Identity()}};
        std::set<int64_t> unaligned;  // tried, no transform agreed: each stays its own view
        addToModel(snapshots[ref], Eigen::Isometry3d::Identity(), {});
        std::vector<size_t> modelRows;  // rows of the aligned snapshots: what descriptors are matched to
        for (size_t i : snapshots[ref]) modelRows.push_back(i);
        // Each unaligned row's nearest and second nearest model rows by descriptor, of different
        // points, kept up to date as the model grows (each pair of rows compared once).
        std::map<size_t, NearestOfAnotherPoint> nearest;
        std::map<int64_t, size_t> scanned;  // snapshot -> model rows it has been compared with
        const bool haveDescriptors = set.descriptors.rows == int(rows);
        // A snapshot's correspondences with the model, as (its row, model point): the trajectories it
        // shares with it, then its other features by descriptor (Lowe's ratio against another point).
        auto correspondences = [&](int64_t snapshot, const std::vector<size_t>& r) {
            std::vector<std::pair<size_t, int64_t>> out;
            size_t& from = scanned[snapshot];
            for (size_t i : r) {
                if (model.count(set.pointOf[i])) {
                    out.emplace_back(i, set.pointOf[i]);
                    continue;
                }
                if (!haveDescriptors) continue;
                NearestOfAnotherPoint& n = nearest[i];
                for (size_t k = from; k < modelRows.size(); ++k) {
                    size_t j = modelRows[k];
                    double d = cv::norm(set.descriptors.row(int(i)), set.descriptors.row(int(j)), cv::NORM_L2);
                    n.offer(d, set.pointOf[j]);
                }
                if (n.passes(params.ratio, maxDistance) && model.count(n.point))
                    out.emplace_back(i, n.point);
            }
            from = modelRows.size();
            return out;
        };
        while (true) {
            // The unaligned snapshot with most correspondences with the model goes next.
            int64_t next = 0;
            bool any = false;
            std::vector<std::pair<size_t, int64_t>> pairs;
            for (const auto& [s, r] : snapshots) {
                if (pose.count(s) || unaligned.count(s)) continue;
                auto c = correspondences(s, r);
                if (!any || c.size() > pairs.size()) pairs = std::move(c), next = s, any = true;
            }
            if (!any || int(pairs.size()) < params.min_shared) break;
            Eigen::Matrix3Xd p(3, long(pairs.size())), q(3, long(pairs.size()));
            for (size_t k = 0; k < pairs.size(); ++k) {
                const auto& m = model.at(pairs[k].second);
                p.col(long(k)) = set.positions_m[pairs[k].first].cast<double>();
                q.col(long(k)) = m.first / m.second;
            }
            RigidFit fit;
            if (fitRigidRansac(p, q, params.tolerance_m, kIterations, rng, fit) && int(fit.inliers.size()) >= params.min_shared) {
                // The trajectories it shares that disagree with the fit are not added to the model.
                std::set<int64_t> outliers;
                std::vector<bool> in(pairs.size(), false);
                for (long k : fit.inliers) in[size_t(k)] = true;
                for (size_t k = 0; k < pairs.size(); ++k)
                    if (!in[k] && set.pointOf[pairs[k].first] == pairs[k].second) outliers.insert(pairs[k].second);
                const Eigen::Isometry3d& T = fit.transform;
                pose[next] = T;
                addToModel(snapshots[next], T, outliers);
                modelRows.insert(modelRows.end(), snapshots[next].begin(), snapshots[next].end());
                ++merged;
                // The model grew: a snapshot that had too little in common with it may have enough now.
                unaligned.clear();
            } else {
                unaligned.insert(next);
            }
        }
        for (const auto& [s, T] : pose) {
            if (s == ref) continue;
            for (size_t i : snapshots[s]) {
                set.positions_m.mut(i) = (T * set.positions_m[i].cast<double>()).cast<float>();
                set.snapshotOf.mut(i) = ref;
            }
        }
    }
    return merged;
}

}  // namespace heft
