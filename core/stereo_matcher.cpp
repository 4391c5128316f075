#include "core/stereo_matcher.h"

#include "core/error.h"
#include "core/parallel_tasks.h"

#include <opencv2/core/hal/hal.hpp>
#include <opencv2/core/utility.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <optional>

// Function clones need x86-64 and the ifunc loader of GCC or clang; elsewhere one build.
#if defined(__x86_64__) && defined(__GNUC__) && defined(__linux__)
#define HEFT_AVX2_CLONES __attribute__((target_clones("avx2", "default")))
#else
#define HEFT_AVX2_CLONES
#endif

namespace heft {

void StereoParams::bind(ParamSet& set, const std::string& prefix) {
    auto& params = *this;
    HEFT_STEREO_PARAMS(HEFT_PARAM_BIND)
    set.addGroupRule(prefix, [this] { validate(); });
}

void StereoParams::validate() const {
    const std::string prefix = "stereo.";
    HEFT_STEREO_PARAMS(HEFT_PARAM_CHECK)
    if (max_disparity_px <= min_disparity_px)
        throw Error("stereo.max_disparity_px must exceed stereo.min_disparity_px");
    if (max_depth_m > 0 && max_depth_m <= min_depth_m)
        throw Error("stereo.max_depth_m must exceed stereo.min_depth_m (or be 0: none)");
}

double orientationDifference(double a, double b) {
    double d = std::fmod(std::abs(a - b), 360.0);
    return d > 180.0 ? 360.0 - d : d;
}

namespace {

// Fewer left features than this per task are matched on one core: a task's start costs more.
constexpr int kMinFeaturesPerTask = 32;

// Keypoints bucketed by integer row and sorted by x inside each row: the epipolar search visits
// only the rows of the band and the x range of the disparity window, never all pairs.
class RowIndex {
public:
    RowIndex(const std::vector<cv::KeyPoint>& kps, int rows) : kps_(kps), rows_(size_t(rows)) {
        for (int i = 0; i < int(kps.size()); ++i) {
            int r = int(std::lround(kps[i].pt.y));
            if (r >= 0 && r < rows) rows_[r].push_back(i);
        }
        for (auto& row : rows_)
            std::sort(row.begin(), row.end(), [&](int a, int b) { return kps_[a].pt.x < kps_[b].pt.x; });
    }
    // Calls f(index) for keypoints with |y - y0| <= tol and xMin <= x <= xMax.
    template <class F>
    void forEach(float y0, float tol, float xMin, float xMax, F&& f) const {
        int r0 = std::max(0, int(std::floor(y0 - tol - 0.5f))), r1 = std::min(int(rows_.size()) - 1, int(std::ceil(y0 + tol + 0.5f)));
        for (int r = r0; r <= r1; ++r) {
            const auto& row = rows_[r];
            auto it = std::lower_bound(row.begin(), row.end(), xMin, [&](int i, float x) { return kps_[i].pt.x < x; });
            for (; it != row.end() && kps_[*it].pt.x <= xMax; ++it)
                if (std::abs(kps_[*it].pt.y - y0) <= tol) f(*it);
        }
    }

private:
    const std::vector<cv::KeyPoint>& kps_;
    std::vector<std::vector<int>> rows_;
};

struct Nearest {
    int best = -1;
    float bestDist = std::numeric_limits<float>::infinity();
    float secondDist = std::numeric_limits<float>::infinity();
};

float descriptorDistance(const cv::Mat& a, int i, const cv::Mat& b, int j) {
    return std::sqrt(cv::hal::normL2Sqr_(a.ptr<float>(i), b.ptr<float>(j), a.cols));
}

// NCC of the left patch centred at (cx, cy) with `count` right patches on the same rows, the k-th
// starting at column x0 + k: written out rather than through cv::matchTemplate, whose set-up cost
// per call dominated at thousands of small calls per frame (7 us for 7 scores). The right
// patches' sums slide along the row; the cross term is the only full patch product. Scores of a
// flat patch (either side) are NaN. The caller keeps every patch inside both images.
// Built twice, for AVX2 and for the baseline, the better chosen when the program loads: the
// loops run 8 floats wide instead of 4. No FMA in either (a fused multiply-add would round
// differently): the scores are the same to the bit on every machine.
HEFT_AVX2_CLONES
void nccAlongRow(const cv::Mat& L, const cv::Mat& R, int cx, int cy, int halfWin, int x0, int count, float* ncc) {
    const int w = 2 * halfWin + 1, n = w * w;
    thread_local std::vector<float> lz;
    lz.resize(size_t(n));
    float meanL = 0;
    for (int y = 0; y < w; ++y) {
        const uchar* row = L.ptr<uchar>(cy - halfWin + y) + cx - halfWin;
        for (int x = 0; x < w; ++x) meanL += (lz[size_t(y * w + x)] = row[x]);
    }
    meanL /= float(n);
    float varL = 0;
    for (auto& v : lz) v -= meanL, varL += v * v;
    // Every shift at once, in loops the compiler vectorises: for each patch pixel one pass over
    // the shifts. Each shift's sums still add the same terms in the same order as one shift at a
    // time would (rows, then columns).
    const int span = count + w - 1;
    thread_local std::vector<float> buffers;
    buffers.assign(size_t(3 * count + 3 * span), 0.f);
    float* __restrict cross = buffers.data();
    float* __restrict sumOf = cross + count;
    float* __restrict sqOf = sumOf + count;
    float* __restrict colSum = sqOf + count;  // per right column over the patch rows
    float* __restrict colSq = colSum + span;
    float* __restrict rightRow = colSq + span;
    for (int y = 0; y < w; ++y) {
        const uchar* row = R.ptr<uchar>(cy - halfWin + y) + x0;
        for (int j = 0; j < span; ++j) rightRow[j] = float(row[j]);
        for (int j = 0; j < span; ++j) colSum[j] += rightRow[j], colSq[j] += rightRow[j] * rightRow[j];
        // Four patch columns per pass over the shifts, the sum kept in a register between them
        // (a quarter of the loads and stores of cross), added in the same order as one by one.
        const float* l = &lz[size_t(y * w)];
        int x = 0;
        for (; x + 4 <= w; x += 4) {
            const float l0 = l[x], l1 = l[x + 1], l2 = l[x + 2], l3 = l[x + 3];
            const float* at = rightRow + x;
            for (int k = 0; k < count; ++k) {
                float c = cross[k];
                c += l0 * at[k];
                c += l1 * at[k + 1];
                c += l2 * at[k + 2];
                c += l3 * at[k + 3];
                cross[k] = c;
            }
        }
        for (; x < w; ++x) {
            const float lx = l[x];
            const float* at = rightRow + x;
            for (int k = 0; k < count; ++k) cross[k] += lx * at[k];
        }
    }
    for (int j = 0; j < w; ++j)
        for (int k = 0; k < count; ++k) sumOf[k] += colSum[k + j], sqOf[k] += colSq[k + j];
    const float nf = float(n), nan = std::numeric_limits<float>::quiet_NaN();
    // The scores in one branch-free pass that vectorises (the file is built without errno for
    // sqrt), the flat patches marked in a second.
    for (int k = 0; k < count; ++k) {
        const float varR = sqOf[k] - sumOf[k] * sumOf[k] / nf;
        sqOf[k] = varR;
        ncc[k] = cross[k] / std::sqrt(varL * std::max(varR, 0.f));
    }
    if (!(varL > 1e-6f)) return std::fill(ncc, ncc + count, nan);
    for (int k = 0; k < count; ++k)
        if (!(sqOf[k] > 1e-6f)) ncc[k] = nan;
}

// A small left patch correlated with right patches shifted along the row around xr: a parabola
// through the best score and its neighbours gives the sub-pixel right x; the peak score says
// whether the two patches show the same surface (it drops where the keypoint straddles a depth
// discontinuity, whose two sides shift by different disparities).
struct PatchMatch {
    float xRight = 0;
    float score = -1;  // peak NCC; -1 when the patch leaves the image, is flat or peaks on the border
};

constexpr int kRefineSearch_px = 3;  // right patches tried either side of SIFT's right x

PatchMatch refineByCorrelation(const cv::Mat& L, const cv::Mat& R, cv::Point2f pl, float xr, int halfWin) {
    constexpr int search = kRefineSearch_px, count = 2 * search + 1;
    PatchMatch out{xr, -1.f};
    int cyl = int(std::lround(pl.y)), cxl = int(std::lround(pl.x));
    // The right patch is centred where the left keypoint's rounding puts it.
    int cxr = int(std::lround(xr - (pl.x - float(cxl))));
    cv::Rect lRect(cxl - halfWin, cyl - halfWin, 2 * halfWin + 1, 2 * halfWin + 1);
    cv::Rect rRect(cxr - halfWin - search, cyl - halfWin, 2 * halfWin + 1 + 2 * search, 2 * halfWin + 1);
    cv::Rect bounds(0, 0, L.cols, L.rows);
    if ((lRect & bounds) != lRect || (rRect & bounds) != rRect) return out;
    float s[count];
    nccAlongRow(L, R, cxl, cyl, halfWin, rRect.x, count, s);
    int best = -1;
    for (int k = 0; k < count; ++k)
        if (std::isfinite(s[k]) && (best < 0 || s[k] > s[best])) best = k;  // the first of equal scores
    if (best <= 0 || best == count - 1 || !std::isfinite(s[best - 1]) || !std::isfinite(s[best + 1])) return out;
    float a = s[best - 1], b = s[best], c = s[best + 1];
    float denom = a - 2 * b + c;
    float offset = denom < 0 ? 0.5f * (a - c) / denom : 0.f;
    out.xRight = float(cxr - search + best) + offset + (pl.x - float(cxl));
    out.score = b;
    return out;
}

// Block matching at one pixel over the whole disparity window: the disparity whose right patch
// correlates best (NCC) with the left patch. NaN when the window leaves the image or every
// patch is flat.
float blockMatchDisparity(const cv::Mat& L, const cv::Mat& R, cv::Point2f p, int halfWin, float minD, float maxD) {
    int cy = int(std::lround(p.y)), cx = int(std::lround(p.x));
    int d0 = std::max(0, int(std::ceil(minD))), d1 = std::min(int(std::floor(maxD)), cx - halfWin);
    cv::Rect patch(cx - halfWin, cy - halfWin, 2 * halfWin + 1, 2 * halfWin + 1);
    if (d1 <= d0 || (patch & cv::Rect(0, 0, L.cols, L.rows)) != patch) return std::numeric_limits<float>::quiet_NaN();
    // Indexed from the largest disparity (k = d1 - d), so the right patches run left to right:
    // the patch of disparity d1 - k starts k columns right of the first.
    const int nd = d1 - d0 + 1;
    thread_local std::vector<float> ncc;
    ncc.resize(size_t(nd));
    nccAlongRow(L, R, cx, cy, halfWin, cx - d1 - halfWin, nd, ncc.data());
    float best = -2.f;
    int bestD = d0;
    for (int k = nd - 1; k >= 0; --k)  // ascending disparity: the first of equal scores wins
        if (std::isfinite(ncc[size_t(k)]) && ncc[size_t(k)] > best) best = ncc[size_t(k)], bestD = d1 - k;
    return best > -2.f ? float(bestD) : std::numeric_limits<float>::quiet_NaN();
}

}  // namespace

StereoMatcher::StereoMatcher(StereoParams params, StereoCalibration calibration)
    : params_(std::move(params)), calib_(std::move(calibration)) {
    params_.validate();
}

StereoFeatureSet StereoMatcher::match(const ImageFeatures& L, const ImageFeatures& R, const cv::Mat& leftImage,
                                      const cv::Mat& rightImage) const {
    auto t0 = std::chrono::steady_clock::now();
    StereoFeatureSet out;
    out.leftCount = L.keypoints.size();
    out.rightCount = R.keypoints.size();
    const bool improved = params_.improved();
    float minD = float(params_.min_disparity_px), maxD = float(params_.max_disparity_px);
    if (improved) {
        // Depth limits of the workspace become disparity limits.
        if (params_.max_depth_m > 0) minD = std::max(minD, float(calib_.disparityAtDepth(params_.max_depth_m)));
        if (params_.min_depth_m > 0) maxD = std::min(maxD, float(calib_.disparityAtDepth(params_.min_depth_m)));
    }
    const float tol = float(improved ? params_.improved_row_tolerance_px : params_.row_tolerance_px);
    const double oriGate = improved ? params_.improved_orientation_threshold_deg : params_.orientation_threshold_deg;
    const double descGate = improved ? params_.improved_descriptor_threshold : params_.descriptor_threshold;
    int rows = std::max(calib_.imageSize().height, 1);
    for (const auto& kp : L.keypoints) rows = std::max(rows, int(kp.pt.y) + 2);
    for (const auto& kp : R.keypoints) rows = std::max(rows, int(kp.pt.y) + 2);
    RowIndex rightRows(R.keypoints, rows);
    std::optional<RowIndex> leftRows;
    if (improved && params_.left_right_check) leftRows.emplace(L.keypoints, rows);

    cv::Mat greyL, greyR;
    if (improved && params_.subpixel && !leftImage.empty() && !rightImage.empty() && !L.keypoints.empty()) {
        // Only the rows the patches can reach are converted (every read is within the patch's
        // half size plus the edge probe of a keypoint's row): with a feature region, a band.
        float top = L.keypoints[0].pt.y, bottom = top;
        for (const auto& kp : L.keypoints) top = std::min(top, kp.pt.y), bottom = std::max(bottom, kp.pt.y);
        const int reach = params_.patch_half_size_px + int(std::ceil(params_.edge_probe_px)) + 2;
        const int r0 = std::clamp(int(std::floor(top)) - reach, 0, leftImage.rows);
        const int r1 = std::clamp(int(std::ceil(bottom)) + reach + 1, r0, leftImage.rows);
        // Into buffers kept by the thread from frame to frame: a fresh 300 kB image per frame
        // is mapped and unmapped by malloc, and each unmapping interrupts the other core's SIFT.
        thread_local cv::Mat bufferL, bufferR;
        auto grey = [&](const cv::Mat& image, cv::Mat& buffer) {
            if (image.channels() != 3) return image;
            buffer.create(image.size(), CV_8U);
            cv::Mat band = buffer.rowRange(r0, r1);
            cv::cvtColor(image.rowRange(r0, r1), band, cv::COLOR_BGR2GRAY);
            return buffer;
        };
        greyL = grey(leftImage, bufferL);
        greyR = grey(rightImage, bufferR);
    }

    // One left feature's search, refinement and checks: reads only, so the features can be
    // matched on all cores (the block matching of improved mode is most of the stage's time).
    auto matchOne = [&](int i) -> std::optional<StereoFeature> {
        const cv::KeyPoint& kl = L.keypoints[i];
        Nearest n;
        rightRows.forEach(kl.pt.y, tol, kl.pt.x - maxD, kl.pt.x - minD, [&](int j) {
            if (!(kl.pt.x - R.keypoints[j].pt.x > minD)) return;  // strictly positive disparity
            // Improved mode gates by orientation before choosing the nearest; the paper takes the
            // nearest first and then tests its orientation.
            if (improved && orientationDifference(kl.angle, R.keypoints[j].angle) > oriGate)
                return;
            float d = descriptorDistance(L.descriptors, i, R.descriptors, j);
            if (d < n.bestDist) {
                // OpenCV's SIFT may emit one location twice with two orientations: a duplicate of
                // the best is not a rival for the uniqueness test.
                bool sameSpot = n.best >= 0 && cv::norm(R.keypoints[n.best].pt - R.keypoints[j].pt) < 1.0;
                if (!sameSpot) n.secondDist = n.bestDist;
                n.bestDist = d;
                n.best = j;
            } else if (d < n.secondDist && cv::norm(R.keypoints[n.best].pt - R.keypoints[j].pt) >= 1.0) {
                n.secondDist = d;
            }
        });
        if (n.best < 0) return std::nullopt;
        const cv::KeyPoint& kr = R.keypoints[n.best];
        double oriDiff = orientationDifference(kl.angle, kr.angle);
        if (oriDiff > oriGate) return std::nullopt;
        if (n.bestDist > descGate) return std::nullopt;
        if (improved) {
            if (n.bestDist >= params_.uniqueness_ratio * n.secondDist) return std::nullopt;
            if (leftRows) {
                int back = -1;
                float backDist = std::numeric_limits<float>::infinity();
                leftRows->forEach(kr.pt.y, tol, kr.pt.x + minD, kr.pt.x + maxD, [&](int k) {
                    float d = descriptorDistance(R.descriptors, n.best, L.descriptors, k);
                    if (d < backDist) backDist = d, back = k;
                });
                if (back != i && !(back >= 0 && cv::norm(L.keypoints[back].pt - kl.pt) < 1.0)) return std::nullopt;
            }
        }
        StereoFeature f;
        f.left = kl;
        f.right = kr;
        f.xRight = kr.pt.x;
        if (!greyL.empty()) {
            PatchMatch pm = refineByCorrelation(greyL, greyR, kl.pt, kr.pt.x, params_.patch_half_size_px);
            if (pm.score < params_.min_patch_correlation) return std::nullopt;
            f.xRight = pm.xRight;
            if (params_.disparity_agreement_px > 0) {
                // Block matching at the keypoint and around it must agree with the SIFT disparity:
                // a keypoint beside a depth edge sees its two sides move apart.
                const float r = float(params_.edge_probe_px), d = kl.pt.x - f.xRight;
                const cv::Point2f probes[5] = {{0, 0}, {r, 0}, {-r, 0}, {0, r}, {0, -r}};
                const int hw = params_.patch_half_size_px;
                const float tolD = float(params_.disparity_agreement_px);
                int disagree = 0;
                for (int k = 0; k < (r > 0 ? 5 : 1) && disagree <= params_.edge_probe_outliers; ++k) {
                    float bm = blockMatchDisparity(greyL, greyR, kl.pt + probes[k], hw, minD, maxD);
                    if (std::isfinite(bm) && std::abs(bm - d) > tolD) disagree += k == 0 ? 99 : 1;
                }
                if (disagree > params_.edge_probe_outliers) return std::nullopt;
            }
        }
        f.descriptorDistance = n.bestDist;
        f.orientationDifference = float(oriDiff);
        f.leftIndex = i;
        f.rightIndex = n.best;
        f.position_m = calib_.triangulate(kl.pt.x, kl.pt.y, f.xRight);
        if (!std::isfinite(f.position_m.z())) return std::nullopt;
        return f;
    };
    const int count = int(L.keypoints.size());
    std::vector<std::optional<StereoFeature>> matched(static_cast<size_t>(count));
    // Only the correlation checks are worth the cores; the plain search is a fraction of a ms.
    const int tasks = !greyL.empty() && count >= kMinFeaturesPerTask * 2
                          ? std::clamp(std::min(cv::getNumThreads(), count / kMinFeaturesPerTask), 1, 16)
                          : 1;
    runTasks(tasks, [&](int t) {
        for (int i = t; i < count; i += tasks) matched[size_t(i)] = matchOne(i);  // interleaved: even loads
    });
    std::vector<int> kept;
    for (int i = 0; i < count; ++i)
        if (matched[size_t(i)]) {
            out.features.push_back(*matched[size_t(i)]);
            kept.push_back(i);
        }
    out.descriptors.create(int(kept.size()), L.descriptors.cols > 0 ? L.descriptors.cols : 128, CV_32F);
    for (size_t k = 0; k < kept.size(); ++k) L.descriptors.row(kept[k]).copyTo(out.descriptors.row(int(k)));
    out.match_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    return out;
}

StereoFeatureExtractor::StereoFeatureExtractor(SiftParams sift, StereoParams stereo, StereoCalibration calibration)
    : sift_(sift), matcher_(std::move(stereo), std::move(calibration)) {}

StereoFeatureSet StereoFeatureExtractor::process(const cv::Mat& left, const cv::Mat& right,
                                                 const StereoRegions* regions) const {
    if (left.empty() || right.empty()) throw Error("stereo frame: empty image");
    if (left.size() != right.size())
        throw Error("stereo frame: left " + std::to_string(left.cols) + "x" + std::to_string(left.rows) +
                    " and right " + std::to_string(right.cols) + "x" + std::to_string(right.rows) + " differ in size");
    auto t0 = std::chrono::steady_clock::now();
    ImageFeatures fl, fr;
    double lm = 0, rm = 0;
    sift_.extractPair(left, right, fl, fr, &lm, &rm, regions ? &regions->left : nullptr,
                      regions ? &regions->right : nullptr);
    double siftMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    StereoFeatureSet out = matcher_.match(fl, fr, left, right);
    out.siftLeft_ms = lm;
    out.siftRight_ms = rm;
    out.sift_ms = siftMs;
    return out;
}

}  // namespace heft
