#include "core/error.h"
#include "core/label/grab_cut.h"

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

TEST(GrabCut, AStrokeGrowsToTheObjectAndNoFurther) {
    // A textured red square on a textured blue background; a stroke across it, as an operator
    // marks an object (the margin around the stroke must take in the whole object).
    cv::Mat image(200, 240, CV_8UC3, cv::Scalar(200, 60, 40));
    cv::Mat noise(image.size(), CV_8UC3);
    cv::randu(noise, 0, 30);
    cv::rectangle(image, cv::Rect(80, 60, 80, 70), cv::Scalar(30, 40, 210), cv::FILLED);
    image += noise;
    cv::Mat mask(image.size(), CV_8U, cv::Scalar(0));
    cv::line(mask, {90, 70}, {150, 120}, cv::Scalar(2), 5);
    cv::Mat grown = heft::growStrokes(image, mask, 2);
    cv::Mat square(image.size(), CV_8U, cv::Scalar(0));
    square(cv::Rect(80, 60, 80, 70)).setTo(255);
    int inside = cv::countNonZero((grown == 2) & square), outside = cv::countNonZero((grown == 2) & ~square);
    EXPECT_GT(inside, 0.9 * 80 * 70) << inside;
    EXPECT_LT(outside, 0.05 * 80 * 70) << outside;
    // Other classes outside the grown region are untouched; no stroke: nothing changes.
    cv::Mat other = mask.clone();
    other(cv::Rect(0, 0, 10, 10)).setTo(1);
    EXPECT_EQ(cv::countNonZero(heft::growStrokes(image, other, 2)(cv::Rect(0, 0, 10, 10)) != 1), 0);
    EXPECT_EQ(cv::countNonZero(heft::growStrokes(image, cv::Mat(image.size(), CV_8U, cv::Scalar(0)), 3)), 0);
    EXPECT_THROW(heft::growStrokes(cv::Mat(image.size(), CV_8U), mask, 2), heft::Error);
}
