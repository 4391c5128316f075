#include "core/rgbd/table_top.h"

#include "core/error.h"
#include "core/io/atomic_file.h"
#include "core/rgbd/pcd_header.h"

#include <pcl/ModelCoefficients.h>
#include <pcl/PCLPointCloud2.h>
#include <pcl/common/io.h>
#include <pcl/conversions.h>
#include <pcl/filters/extract_indices.h>
#include <pcl/filters/voxel_grid.h>
#include <pcl/io/pcd_io.h>
#include <pcl/kdtree/kdtree_flann.h>
#include <pcl/point_types.h>
#include <pcl/sample_consensus/method_types.h>
#include <pcl/sample_consensus/model_types.h>
#include <pcl/search/kdtree.h>
#include <pcl/segmentation/euclidean_cluster_comparator.h>
#include <pcl/segmentation/extract_clusters.h>
#include <pcl/segmentation/lccp_segmentation.h>
#include <pcl/segmentation/sac_segmentation.h>
#include <pcl/segmentation/supervoxel_clustering.h>

#include <opencv2/imgproc.hpp>

#include <chrono>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <unistd.h>

namespace heft {

size_t Cloud::validPoints() const {
    size_t n = 0;
    for (const auto& p : xyz) n += p.allFinite();
    return n;
}

Cloud loadPcd(const std::string& path) {
    checkPcdFile(path);  // PCL trusts the header: a bad one crashes, hangs or exhausts it
    pcl::PCLPointCloud2 blob;
    int rc = -1;
    try {
        rc = pcl::io::loadPCDFile(path, blob);
    } catch (const std::exception& e) {
        throw Error(path + ": not a readable PCD file (" + e.what() + ")");
    }
    if (rc < 0) throw Error(path + ": not a readable PCD file (truncated, or not PCD)");
    for (const char* f : {"x", "y", "z"})
        if (pcl::getFieldIndex(blob, f) < 0) throw Error(path + ": has no '" + f + "' field (fields: " + pcl::getFieldsList(blob) + ")");
    Cloud c;
    c.width = int(blob.width), c.height = int(blob.height);
    pcl::PointCloud<pcl::PointXYZ> xyz;
    pcl::fromPCLPointCloud2(blob, xyz);
    for (const auto& p : xyz.points) c.xyz.emplace_back(p.x, p.y, p.z);
    if (pcl::getFieldIndex(blob, "rgba") >= 0 || pcl::getFieldIndex(blob, "rgb") >= 0) {
        pcl::PointCloud<pcl::PointXYZRGBA> rgb;
        pcl::fromPCLPointCloud2(blob, rgb);
        for (const auto& p : rgb.points) c.rgb.push_back({p.r, p.g, p.b});
    }
    if (pcl::getFieldIndex(blob, "label") >= 0) {
        pcl::PointCloud<pcl::PointXYZL> l;
        pcl::fromPCLPointCloud2(blob, l);
        for (const auto& p : l.points) c.labels.push_back(p.label);
    }
    if (c.validPoints() == 0) throw Error(path + ": every point is NaN or infinite");
    return c;
}

void savePcdWithLabels(const Cloud& cloud, const std::vector<uint32_t>& labels, const std::string& path) {
    pcl::PointCloud<pcl::PointXYZRGBL> out;
    out.width = uint32_t(cloud.width), out.height = uint32_t(cloud.height), out.is_dense = false;
    out.points.resize(cloud.xyz.size());
    for (size_t i = 0; i < cloud.xyz.size(); ++i) {
        auto& p = out.points[i];
        p.x = cloud.xyz[i].x(), p.y = cloud.xyz[i].y(), p.z = cloud.xyz[i].z();
        if (!cloud.rgb.empty()) p.r = cloud.rgb[i][0], p.g = cloud.rgb[i][1], p.b = cloud.rgb[i][2];
        p.label = labels.at(i);
    }
    // PCL writes in place: write beside the target, then rename, so a failed write leaves the old file.
    checkWritable(path);
    std::filesystem::path target(path), tmp = target;
    tmp += ".tmp-" + std::to_string(::getpid());
    if (pcl::io::savePCDFileBinaryCompressed(tmp.string(), out) < 0) {
        std::error_code ec;
        std::filesystem::remove(tmp, ec);
        throw Error(path + ": writing the labelled cloud failed (disk full?); nothing was changed");
    }
    std::error_code ec;
    std::filesystem::rename(tmp, target, ec);
    if (ec) {
        std::filesystem::remove(tmp, ec);
        throw Error(path + ": cannot replace it (" + ec.message() + ")");
    }
}

namespace {

using Xyz = pcl::PointCloud<pcl::PointXYZ>;

// The segments (lists of indices into `objects`) found by LCCP on the plane-free cloud.
std::vector<pcl::Indices> lccpSegments(const Xyz::Ptr& objects, const ExtractParams& p) {
    pcl::PointCloud<pcl::PointXYZRGBA>::Ptr cloud(new pcl::PointCloud<pcl::PointXYZRGBA>);
    for (const auto& q : objects->points) {
        pcl::PointXYZRGBA r;
        r.x = q.x, r.y = q.y, r.z = q.z, r.rgba = 0xff808080u;
        cloud->push_back(r);
    }
    pcl::SupervoxelClustering<pcl::PointXYZRGBA> super(float(p.supervoxel_m), float(p.seed_m));
    super.setUseSingleCameraTransform(false);
    super.setInputCloud(cloud);
    super.setColorImportance(0.0f), super.setSpatialImportance(1.0f), super.setNormalImportance(4.0f);
    std::map<uint32_t, pcl::Supervoxel<pcl::PointXYZRGBA>::Ptr> supervoxels;
    super.extract(supervoxels);
    std::multimap<uint32_t, uint32_t> adjacency;
    super.getSupervoxelAdjacency(adjacency);
    pcl::LCCPSegmentation<pcl::PointXYZRGBA> lccp;
    lccp.setConcavityToleranceThreshold(float(p.concavity_deg));
    lccp.setSanityCheck(true);
    lccp.setSmoothnessCheck(true, float(p.supervoxel_m), float(p.seed_m), 0.1f);
    lccp.setKFactor(0);
    lccp.setInputSupervoxels(supervoxels, adjacency);
    lccp.setMinSegmentSize(3);
    lccp.segment();
    pcl::PointCloud<pcl::PointXYZL>::Ptr labelled = super.getLabeledCloud();
    lccp.relabelCloud(*labelled);
    // The labelled cloud is the supervoxels' voxel cloud: each object point takes its nearest.
    pcl::KdTreeFLANN<pcl::PointXYZL> tree;
    tree.setInputCloud(labelled);
    std::map<uint32_t, pcl::Indices> byLabel;
    pcl::Indices nn(1);
    std::vector<float> d2(1);
    for (size_t i = 0; i < cloud->size(); ++i) {
        pcl::PointXYZL q;
        q.x = cloud->points[i].x, q.y = cloud->points[i].y, q.z = cloud->points[i].z;
        if (tree.nearestKSearch(q, 1, nn, d2) == 1 && labelled->points[size_t(nn[0])].label != 0)
            byLabel[labelled->points[size_t(nn[0])].label].push_back(int(i));
    }
    std::vector<pcl::Indices> out;
    for (auto& [l, idx] : byLabel) out.push_back(std::move(idx));
    return out;
}

}  // namespace

Extraction extractTableTop(const Cloud& cloud, const ExtractParams& params) {
    params.validate();
    auto t0 = std::chrono::steady_clock::now();
    Xyz::Ptr finite(new Xyz);
    auto kept = [&](const Eigen::Vector3f& p) { return p.allFinite() && (params.max_depth_m <= 0 || p.z() <= params.max_depth_m); };
    for (const auto& p : cloud.xyz)
        if (kept(p)) finite->push_back(pcl::PointXYZ(p.x(), p.y(), p.z()));
    if (finite->empty())
        throw Error("the cloud has no finite point within " + std::to_string(params.max_depth_m) + " m (extract.max_depth_m)");
    // 1. Voxel grid.
    Xyz::Ptr voxels(new Xyz);
    pcl::VoxelGrid<pcl::PointXYZ> grid;
    grid.setInputCloud(finite);
    grid.setLeafSize(float(params.voxel_m), float(params.voxel_m), float(params.voxel_m));
    grid.filter(*voxels);
    // 2. The dominant plane by RANSAC, its inliers removed.
    pcl::ModelCoefficients coefficients;
    pcl::PointIndices::Ptr inliers(new pcl::PointIndices);
    pcl::SACSegmentation<pcl::PointXYZ> sac;
    sac.setOptimizeCoefficients(true);
    sac.setModelType(pcl::SACMODEL_PLANE);
    sac.setMethodType(pcl::SAC_RANSAC);
    sac.setDistanceThreshold(params.plane_distance_m);
    sac.setMaxIterations(params.plane_iterations);
    sac.setInputCloud(voxels);
    sac.segment(*inliers, coefficients);
    if (inliers->indices.size() < 3 || coefficients.values.size() != 4)
        throw Error("no plane found (" + std::to_string(voxels->size()) + " voxels): is there a table in the cloud?");
    Extraction out;
    for (int k = 0; k < 4; ++k) out.plane[size_t(k)] = coefficients.values[size_t(k)];
    out.planeInliers = inliers->indices.size();
    Xyz::Ptr objects(new Xyz);
    pcl::ExtractIndices<pcl::PointXYZ> extract;
    extract.setInputCloud(voxels);
    extract.setIndices(inliers);
    extract.setNegative(true);
    extract.filter(*objects);
    // 3. Clusters of what is left.
    std::vector<pcl::Indices> segments;
    if (!objects->empty()) {
        if (params.method == "lccp") {
            segments = lccpSegments(objects, params);
        } else {
            pcl::search::KdTree<pcl::PointXYZ>::Ptr tree(new pcl::search::KdTree<pcl::PointXYZ>);
            tree->setInputCloud(objects);
            std::vector<pcl::PointIndices> clusters;
            pcl::EuclideanClusterExtraction<pcl::PointXYZ> ec;
            ec.setClusterTolerance(params.cluster_tolerance_m);
            ec.setMinClusterSize(1);
            ec.setMaxClusterSize(int(objects->size()));
            ec.setSearchMethod(tree);
            ec.setInputCloud(objects);
            ec.extract(clusters);
            for (auto& c : clusters) segments.push_back(std::move(c.indices));
        }
    }
    // The plane's normal towards the camera (the origin); its inliers' outline in plane coordinates.
    Eigen::Vector3d n(out.plane[0], out.plane[1], out.plane[2]);
    if (out.plane[3] < 0) {
        for (auto& v : out.plane) v = -v;
        n = -n;
    }
    Eigen::Vector3d u = n.unitOrthogonal(), w = n.cross(u);
    auto inPlane = [&](const pcl::PointXYZ& q) {
        Eigen::Vector3d p(q.x, q.y, q.z);
        return cv::Point2f(float(p.dot(u)), float(p.dot(w)));
    };
    std::vector<cv::Point2f> tablePoints, outline;
    for (int i : inliers->indices) tablePoints.push_back(inPlane(voxels->points[size_t(i)]));
    cv::convexHull(tablePoints, outline);
    auto onTable = [&](const pcl::Indices& s) {
        pcl::PointXYZ c(0, 0, 0);
        for (int i : s) c.x += objects->points[size_t(i)].x, c.y += objects->points[size_t(i)].y, c.z += objects->points[size_t(i)].z;
        c.x /= float(s.size()), c.y /= float(s.size()), c.z /= float(s.size());
        double height = out.plane[0] * c.x + out.plane[1] * c.y + out.plane[2] * c.z + out.plane[3];
        return height > 0 && cv::pointPolygonTest(outline, inPlane(c), false) >= 0;
    };
    std::vector<int> voxelLabel(objects->size(), 0);
    int next = 2;
    for (const auto& s : segments) {
        if (int(s.size()) < params.min_cluster_points || int(s.size()) > params.max_cluster_points) continue;
        if (params.on_table && !onTable(s)) continue;
        for (int i : s) voxelLabel[size_t(i)] = next;
        out.clusters.push_back({next++, 0, Eigen::Vector3f::Zero()});
    }
    // 4. Back to the input points: the plane by distance, clusters by the nearest voxel.
    out.labels.assign(cloud.xyz.size(), 0);
    pcl::KdTreeFLANN<pcl::PointXYZ> near;
    if (!objects->empty()) near.setInputCloud(objects);
    const double reach2 = std::pow(1.5 * params.voxel_m, 2);
    std::map<int, size_t> clusterIndex;
    for (size_t i = 0; i < out.clusters.size(); ++i) clusterIndex[out.clusters[i].id] = i;
    pcl::Indices nn(1);
    std::vector<float> d2(1);
    for (size_t i = 0; i < cloud.xyz.size(); ++i) {
        const auto& p = cloud.xyz[i];
        if (!kept(p)) continue;
        double dist = out.plane[0] * p.x() + out.plane[1] * p.y() + out.plane[2] * p.z() + out.plane[3];
        if (std::abs(dist) <= params.plane_distance_m) {
            out.labels[i] = 1;
            continue;
        }
        if (objects->empty() || near.nearestKSearch(pcl::PointXYZ(p.x(), p.y(), p.z()), 1, nn, d2) != 1 || d2[0] > reach2) continue;
        int l = voxelLabel[size_t(nn[0])];
        if (l < 2) continue;
        out.labels[i] = uint32_t(l);
        auto& c = out.clusters[clusterIndex.at(l)];
        c.centroid += p, ++c.points;
    }
    for (auto& c : out.clusters)
        if (c.points) c.centroid /= float(c.points);
    std::erase_if(out.clusters, [](const Extraction::Cluster& c) { return c.points == 0; });
    out.ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

SegmentationScore scoreSegmentation(const std::vector<uint32_t>& truth, const std::vector<uint32_t>& predicted,
                                    bool merged) {
    if (truth.size() != predicted.size()) throw Error("the segmentation and the ground truth differ in size");
    std::map<uint32_t, size_t> gtCount, predCount;
    std::map<std::pair<uint32_t, uint32_t>, size_t> both;
    for (size_t i = 0; i < truth.size(); ++i) {
        if (truth[i] == 0) continue;  // invalid point
        uint32_t g = truth[i] >= 20 ? (merged ? truth[i] / 10 : truth[i]) : 0;
        uint32_t s = predicted[i] >= 2 ? predicted[i] : 0;
        if (g) ++gtCount[g];
        if (s) ++predCount[s];
        if (g && s) ++both[{g, s}];
    }
    auto iou = [&](uint32_t g, uint32_t s) {
        auto it = both.find({g, s});
        size_t inter = it == both.end() ? 0 : it->second;
        return double(inter) / double(gtCount[g] + predCount[s] - inter);
    };
    SegmentationScore r;
    r.objects = int(gtCount.size()), r.segments = int(predCount.size());
    int found = 0;
    double sum = 0;
    for (const auto& [g, n] : gtCount) {
        double best = 0;
        for (const auto& [s, m] : predCount) best = std::max(best, iou(g, s));
        found += best >= 0.5, sum += best;
    }
    int precise = 0;
    for (const auto& [s, m] : predCount) {
        double best = 0;
        for (const auto& [g, n] : gtCount) best = std::max(best, iou(g, s));
        precise += best >= 0.5;
    }
    r.recall50 = r.objects ? double(found) / r.objects : 0;
    r.precision50 = r.segments ? double(precise) / r.segments : 0;
    r.meanBestIou = r.objects ? sum / r.objects : 0;
    return r;
}

}  // namespace heft
