#pragma once
// The live stereo view: left and right images (side by side, or one of them), stereo features,
// correspondences, trajectory trails coloured by label, snapshot markers, the workspace region and
// the gripper's reported position. Wheel zooms about the cursor, dragging pans, a double click
// fits the images again; hovering a trajectory or feature shows what is known about it.
#include "ui/live_frame.h"

#include "ui/image_fit.h"

#include <QWidget>

class QPainter;

#include <optional>

namespace heft::ui {

class StereoView : public QWidget {
    Q_OBJECT
public:
    explicit StereoView(QWidget* parent = nullptr);
    void showFrame(LiveFramePtr frame);
    LiveFramePtr frame() const { return frame_; }
    void setShowMatches(bool on);
    // Overlays the operator can toggle.
    enum Overlay { Features = 1, Trails = 2, Snapshots = 4, Gripper = 8, Detections = 16, Workspace = 32 };
    void setOverlay(Overlay o, bool on);
    bool overlay(Overlay o) const { return overlays_ & o; }
    // Auto: both images when the pane is wide enough for them to get at least kPairShare of the
    // size the left image alone would get, the left image alone otherwise.
    enum class Layout { Auto, SideBySide, LeftOnly, RightOnly };
    static constexpr double kPairShare = 0.75;
    void setLayout(Layout l);
    Layout imageLayout() const { return layout_; }
    Layout shownLayout() const;  // what Auto resolves to at the current size
    // At most this many stereo correspondences are drawn (evenly chosen): more hide the image.
    static constexpr int kMaxCorrespondences = 150;
    int correspondencesDrawn() const { return matchesDrawn_; }
    // Zoom factor over the fitted view (1: both images fit) and the pan in widget pixels.
    void setZoom(double zoom, QPointF about);
    double zoom() const { return zoom_.zoom; }
    void resetZoom();
    // Widget position -> left-image pixel (nullopt outside the left image), and back.
    std::optional<QPointF> toLeftImage(QPointF widget) const;
    QPointF fromLeftImage(QPointF image) const;
    // What hovering at a widget position shows (empty: nothing there).
    QString describeAt(QPointF widget) const;
    // What the last paint cost the GUI thread, in milliseconds.
    double lastPaintMs() const { return paintMs_; }
    QSize sizeHint() const override { return {1280, 480}; }

protected:
    void paintEvent(QPaintEvent*) override;
    void wheelEvent(QWheelEvent* e) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void mouseDoubleClickEvent(QMouseEvent* e) override;

private:
    // Image-to-widget: scale and origin of the left image's (0, 0).
    double scale() const;
    QPointF origin() const;
    LiveFramePtr frame_;
    bool showMatches_ = false;  // dense: the operator turns them on
    int overlays_ = Features | Trails | Snapshots | Gripper | Detections | Workspace;
    Layout layout_ = Layout::Auto;
    int matchesDrawn_ = 0;
    void paintLegend(QPainter& p, int correspondences) const;
    void paintDetectionLabels(QPainter& p) const;
    // paintEvent's layers, in the images' pixels: where the images are (rightAt: x of the right
    // image's origin), the workspace and SIFT region, the features and their correspondences, the
    // teaching's trails and snapshot marks, the detections' inliers and the gripper.
    struct Shown {
        bool left = true, right = true, sideBySide = true;
        double rightAt = 0;
    };
    void paintRegions(QPainter& p, const Shown& shown) const;
    void paintFeatures(QPainter& p, const Shown& shown);
    void paintTrails(QPainter& p) const;
    void paintInliersAndGripper(QPainter& p) const;
    QSize contentSize() const;  // the images shown, side by side or one
    ZoomPan zoom_;
    std::optional<QPointF> dragFrom_;
    double paintMs_ = 0;
};

}  // namespace heft::ui
