#pragma once
// The 3D viewer: feature positions as points coloured by label, trajectories as polylines, boxes
// (the workspace) and camera frustums, with trackball interaction. Debian's VTK Qt module is built
// against Qt5, so this is a QOpenGLWidget of its own driving a vtkGenericOpenGLRenderWindow
// (../shared/docs/TECH-NOTES.md lists what makes it work).
#include <QColor>
#include <QOpenGLWidget>
#include <QVector3D>

#include <memory>
#include <vector>

namespace heft::ui {

struct ScenePoint {
    QVector3D position_m;
    QColor colour;
};

struct ScenePolyline {
    std::vector<QVector3D> points_m;
    QColor colour;
};

struct SceneBox {
    QVector3D min_m, max_m;
    QColor colour;
};

struct Scene3D {
    std::vector<ScenePoint> points;
    std::vector<ScenePolyline> lines;
    std::vector<SceneBox> boxes;
};

class PointCloudView : public QOpenGLWidget {
    Q_OBJECT
public:
    explicit PointCloudView(QWidget* parent = nullptr);
    ~PointCloudView() override;
    // Replaces what is shown; the camera stays where the operator put it.
    void setScene(const Scene3D& scene);
    // Looks at everything shown, from the camera rig's side.
    void resetView();
    size_t pointCount() const;
    // Index into the scene's points of the point under a widget position (-1: none).
    int pick(QPoint at);

signals:
    // A click (press and release without dragging) on a point: its index in the scene's points.
    void picked(int pointIndex);

public:
    // VTK needs an OpenGL 3.2 core context: call before the QApplication is made.
    static void setDefaultSurfaceFormat();

protected:
    void initializeGL() override;
    void paintGL() override;
    void resizeGL(int w, int h) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;
    void mouseReleaseEvent(QMouseEvent* e) override;
    void wheelEvent(QWheelEvent* e) override;

private:
    struct Vtk;
    std::unique_ptr<Vtk> vtk_;
    bool cameraSet_ = false;
    QPoint pressAt_;
};

}  // namespace heft::ui
