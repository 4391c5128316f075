#pragma once
// The labelling canvas: a test image with its label mask over it (one colour per class) and its
// SIFT features coloured by the class under them. Tools: polygon (click the corners, double click
// or Enter closes it and fills it with the current class), brush (drag), feature (a click sets the
// feature under it to the current class, or back to background when it has it already). The wheel
// zooms about the cursor, a right-button drag pans, 0 fits the image again.
#include "ui/image_fit.h"

#include <QImage>
#include <QWidget>

#include <opencv2/core/mat.hpp>

#include <functional>
#include <optional>
#include <vector>

namespace heft::ui {

class LabelCanvas : public QWidget {
    Q_OBJECT
public:
    enum class Tool { Polygon, Brush, Feature };
    explicit LabelCanvas(QWidget* parent = nullptr);
    void setImage(const QImage& image, const std::vector<cv::Point2f>& features);
    // The mask shown (CV_8U, the image's size); the canvas draws on a copy handed to `edited`.
    void setMask(const cv::Mat& mask);
    const cv::Mat& mask() const { return mask_; }
    void setTool(Tool t);
    Tool tool() const { return tool_; }
    void setCurrentClass(int value) { class_ = value; }
    void setBrushRadius(int px) { brush_ = px; }
    void closePolygon();
    QPointF toImage(QPointF widget) const;
    QPointF fromImage(QPointF image) const;
    const std::vector<cv::Point2f>& features() const { return features_; }
    void setZoom(double zoom, QPointF about);
    double zoom() const { return zoom_.zoom; }
    QSize sizeHint() const override { return {800, 600}; }

signals:
    // An edit finished: the mask before and after (for undo).
    void edited(cv::Mat before, cv::Mat after);

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;
    void keyPressEvent(QKeyEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;
    bool event(QEvent* e) override;

private:
    double scale() const;
    void refreshOverlay();
    QImage image_, overlay_;
    cv::Mat mask_, strokeStart_;
    std::vector<cv::Point2f> features_;
    std::vector<QPointF> polygon_;  // image pixels
    Tool tool_ = Tool::Polygon;
    int class_ = 2, brush_ = 8;
    bool painting_ = false;
    ZoomPan zoom_;  // on top of the fitted image
    std::optional<QPointF> panFrom_;
};

// The colour of a class value (0 background, 1 arm, 2.. objects).
QColor classColour(int value);

}  // namespace heft::ui
