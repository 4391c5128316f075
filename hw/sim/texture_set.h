#pragma once
// Images that texture the simulated scene: real photographs from a folder, or a built-in
// procedural set (so a fresh install renders with no data). Each image keeps a mipmap pyramid so
// that minified surfaces are filtered, not aliased.
#include <opencv2/core/mat.hpp>

#include <random>
#include <string>
#include <vector>

namespace heft::hw::sim {

// A region of one texture image mapped onto a surface.
struct TextureSlot {
    int image = 0;
    cv::Rect2d region;  // in level-0 texels
};

class TextureSet {
public:
    // Every .jpg/.jpeg/.png/.bmp/.tif in dir (sorted by name). Throws heft::Error when none load.
    static TextureSet fromFolder(const std::string& dir);
    // `count` synthetic images rich in corners and blobs at many scales; deterministic per seed.
    static TextureSet procedural(int count, unsigned seed);

    // Appends a non-repeating fractal-noise material (wood, cloth) of the given BGR colour and
    // relative contrast; returns its index. Such materials are not handed out by pick().
    int addMaterial(const std::string& name, const cv::Scalar& bgr, double contrast, unsigned seed);
    // Appends an image of its own as a material (the calibration board's pattern); its index.
    int addMaterialImage(const std::string& name, const cv::Mat& bgr);
    int find(const std::string& name) const;  // -1 when absent

    int size() const { return int(levels_.size()); }
    int photoCount() const { return size() - materials_; }
    // Mip level `level` of image i (level 0 is the original, each level halves).
    const cv::Mat& level(int image, int level) const;
    int levelCount(int image) const { return int(levels_[image].size()); }
    const std::string& name(int image) const { return names_[image]; }
    const std::string& origin() const { return origin_; }

    // A distinct region of a random image with the given aspect ratio (width / height).
    TextureSlot pick(std::mt19937& rng, double aspect, double minFraction = 0.45, double maxFraction = 0.9) const;
    // The same, cycling through the images so that consecutive picks use different ones.
    TextureSlot pickFrom(int image, std::mt19937& rng, double aspect, double minFraction = 0.45,
                         double maxFraction = 0.9) const;

private:
    void add(const std::string& name, const cv::Mat& bgr);
    std::vector<std::vector<cv::Mat>> levels_;
    std::vector<std::string> names_;
    std::string origin_;
    int materials_ = 0;
};

}  // namespace heft::hw::sim
