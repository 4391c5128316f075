#include "hw/sim/renderer.h"

#include <gtest/gtest.h>
#include <opencv2/core.hpp>

using namespace heft::hw::sim;

namespace {

struct Flat {
    TextureSet set = TextureSet::procedural(1, 3);
    int grey = set.addMaterial("grey", cv::Scalar(200, 200, 200), 0.3, 5);
    TextureSlot slot() const {
        TextureSlot t;
        t.image = grey;
        t.region = cv::Rect2d(0, 0, 1024, 1024);
        return t;
    }
};

PinholeCamera camera(Eigen::Vector3d eye, Eigen::Vector3d target) {
    return PinholeCamera::lookAt(eye, target, 500, 500, 319.5, 239.5, {640, 480});
}

}  // namespace

TEST(Renderer, PlaneDepthAndLabelsAreExact) {
    Flat f;
    Renderer r(f.set);
    auto cam = camera({0, -2, 0.5}, {0, 0, 0.5});
    std::vector<Facet> facets{makeQuad({0, 0, 0.5}, {0, -1, 0}, {0, 0, 1}, 1.0, 0.6, f.slot(), 7)};
    RenderOutput out;
    r.render(facets, cam, Lighting{}, {0, 0, 0}, true, out);
    EXPECT_NEAR(out.depth.at<float>(240, 320), 2.0f, 1e-5);
    EXPECT_EQ(out.labels.at<uint16_t>(240, 320), 7);
    // The quad spans +-0.5 m at 2 m: +-125 px around the centre.
    EXPECT_EQ(out.labels.at<uint16_t>(240, 319 + 120), 7);
    EXPECT_EQ(out.labels.at<uint16_t>(240, 319 + 130), 0);
    EXPECT_TRUE(std::isinf(out.depth.at<float>(10, 10)));
}

TEST(Renderer, BackFacesAreNotDrawnAndNearerSurfacesWin) {
    Flat f;
    Renderer r(f.set);
    auto cam = camera({0, -2, 0.5}, {0, 0, 0.5});
    std::vector<Facet> facets{makeQuad({0, 0, 0.5}, {0, 1, 0}, {0, 0, 1}, 1.0, 1.0, f.slot(), 1)};  // faces away
    RenderOutput out;
    r.render(facets, cam, Lighting{}, {0, 0, 0}, true, out);
    EXPECT_EQ(out.labels.at<uint16_t>(240, 320), 0);
    facets = {makeQuad({0, 0, 0.5}, {0, -1, 0}, {0, 0, 1}, 1.0, 1.0, f.slot(), 1),
              makeQuad({0, -0.5, 0.5}, {0, -1, 0}, {0, 0, 1}, 0.2, 0.2, f.slot(), 2)};
    r.render(facets, cam, Lighting{}, {0, 0, 0}, true, out);
    EXPECT_EQ(out.labels.at<uint16_t>(240, 320), 2);
    EXPECT_NEAR(out.depth.at<float>(240, 320), 1.5f, 1e-5);
}

TEST(Renderer, SubdividedSurfacesShowNoSeams) {
    Flat f;
    Renderer r(f.set);
    auto cam = camera({0.1, -1.95, 0.6}, {0, 0, 0.3});  // tilted: seams run across pixels
    Facet whole = makeQuad({0, 0, 0.3}, {0, -1, 0}, {0, 0, 1}, 1.6, 1.0, f.slot(), 1);
    std::vector<Facet> tiles;
    addSubdividedQuad(tiles, whole, 4, 3);
    // A seam lets the background show through: render over black and over white and compare.
    RenderOutput black, white;
    Lighting light;
    r.render(tiles, cam, light, {0, 0, 0}, false, black);
    r.render(tiles, cam, light, {255, 255, 255}, false, white);
    int covered = 0, seams = 0;
    for (int y = 1; y < 479; ++y)
        for (int x = 1; x < 639; ++x) {
            bool inside = true;  // away from the quad's own outline
            for (int dy = -1; dy <= 1; ++dy)
                for (int dx = -1; dx <= 1; ++dx) inside = inside && black.depth.at<float>(y + dy, x + dx) < 100;
            if (!inside) continue;
            ++covered;
            cv::Vec3f d = black.colour.at<cv::Vec3f>(y, x) - white.colour.at<cv::Vec3f>(y, x);
            seams += std::abs(d[0]) > 0.5f;
        }
    ASSERT_GT(covered, 50000);
    EXPECT_EQ(seams, 0);
}

TEST(Renderer, CylinderIsClosedAndRound) {
    Flat f;
    Renderer r(f.set);
    auto cam = camera({0, -1, 0.06}, {0, 0, 0.06});
    std::vector<Facet> facets;
    addCylinder(facets, {0, 0, 0}, 0.05, 0.12, 32, f.slot(), f.slot(), 3, 4);
    RenderOutput out;
    r.render(facets, cam, Lighting{}, {0, 0, 0}, true, out);
    EXPECT_EQ(out.labels.at<uint16_t>(240, 320), 3);
    EXPECT_NEAR(out.depth.at<float>(240, 320), 0.95f, 2e-3);  // the front of the side at r = 5 cm
}

TEST(Renderer, KeptRastersOfTheStaticFacetsGiveTheSameImageFrameAfterFrame) {
    // Two static quads (a backdrop and one in front) and a moving one between them, under two
    // lightings: the rasters kept from the first frame draw the second exactly as fresh ones do.
    Flat f;
    Renderer r(f.set);
    auto cam = camera({0, -2, 0.5}, {0, 0, 0.5});
    std::vector<Facet> fixedPart{makeQuad({0, 0.5, 0.5}, {0, -1, 0}, {0, 0, 1}, 3.0, 2.0, f.slot(), 1),
                                 makeQuad({0.2, -0.6, 0.5}, {0, -1, 0}, {0, 0, 1}, 0.3, 0.3, f.slot(), 2)};
    fixedPart[0].backdrop = true;
    std::vector<FacetRaster> kept(fixedPart.size());
    for (int frame = 0; frame < 2; ++frame) {
        std::vector<Facet> facets = fixedPart;
        facets.push_back(makeQuad({0.1 * frame, -0.2, 0.45}, {0.2, -1, 0}, {0, 0, 1}, 0.4, 0.3, f.slot(), 3));
        Lighting light;
        light.gain = frame == 0 ? 1.0 : 0.87;
        RenderOutput fresh, reused;
        r.render(facets, cam, light, {10, 20, 30}, true, fresh);
        r.render(facets, cam, light, {10, 20, 30}, true, reused, &kept);
        EXPECT_EQ(cv::norm(fresh.colour, reused.colour, cv::NORM_INF), 0.0) << frame;
        EXPECT_EQ(cv::norm(fresh.labels, reused.labels, cv::NORM_INF), 0.0) << frame;
        EXPECT_TRUE(kept[0].ready && kept[1].ready);
    }
}
