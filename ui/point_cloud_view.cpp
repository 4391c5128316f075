#include "ui/point_cloud_view.h"

#include <QMouseEvent>
#include <QOpenGLContext>
#include <QOpenGLFunctions>
#include <QSurfaceFormat>
#include <QWheelEvent>

#include <vtkActor.h>
#include <vtkCallbackCommand.h>
#include <vtkCamera.h>
#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkCubeSource.h>
#include <vtkGenericOpenGLRenderWindow.h>
#include <vtkGenericRenderWindowInteractor.h>
#include <vtkInteractorStyleTrackballCamera.h>
#include <vtkNew.h>
#include <vtkOpenGLState.h>
#include <vtkPointPicker.h>
#include <vtkPoints.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataMapper.h>
#include <vtkProperty.h>
#include <vtkRenderer.h>
#include <vtkUnsignedCharArray.h>

namespace heft::ui {

struct PointCloudView::Vtk {
    vtkNew<vtkGenericOpenGLRenderWindow> window;
    vtkNew<vtkRenderer> renderer;
    vtkNew<vtkGenericRenderWindowInteractor> interactor;
    vtkNew<vtkInteractorStyleTrackballCamera> style;
    vtkNew<vtkPolyData> points, lines, boxes;
    vtkNew<vtkPolyDataMapper> pointMapper, lineMapper, boxMapper;
    vtkNew<vtkActor> pointActor, lineActor, boxActor;
    vtkNew<vtkCallbackCommand> makeCurrent, isCurrent, supportsGL, isDirect;
    vtkNew<vtkPointPicker> picker;
};

namespace {

// VTK's camera frame is the left camera's (x right, y down, z forward); shown with y up.
void toVtk(const QVector3D& p, double out[3]) { out[0] = p.x(), out[1] = -p.y(), out[2] = -p.z(); }

void setColours(vtkPolyData* data, const std::vector<QColor>& colours, bool onCells) {
    vtkNew<vtkUnsignedCharArray> c;
    c->SetNumberOfComponents(3);
    c->SetName("colour");
    for (const auto& q : colours) {
        unsigned char rgb[3] = {uchar(q.red()), uchar(q.green()), uchar(q.blue())};
        c->InsertNextTypedTuple(rgb);
    }
    if (onCells) data->GetCellData()->SetScalars(c);
    else data->GetPointData()->SetScalars(c);
}

}  // namespace

void PointCloudView::setDefaultSurfaceFormat() {
    QSurfaceFormat f;
    f.setRenderableType(QSurfaceFormat::OpenGL);
    f.setVersion(3, 2);
    f.setProfile(QSurfaceFormat::CoreProfile);
    f.setDepthBufferSize(24);
    f.setAlphaBufferSize(8);
    f.setStencilBufferSize(0);
    QSurfaceFormat::setDefaultFormat(f);
}

PointCloudView::PointCloudView(QWidget* parent) : QOpenGLWidget(parent), vtk_(std::make_unique<Vtk>()) {
    setMouseTracking(false);
    auto& v = *vtk_;
    v.window->SetOwnContext(false);
    v.window->SetFrameBlitModeToBlitToCurrent();
    v.window->SetReadyForRendering(false);
    v.window->AddRenderer(v.renderer);
    v.renderer->SetBackground(0.12, 0.13, 0.15);
    v.interactor->SetRenderWindow(v.window);
    v.interactor->SetInteractorStyle(v.style);
    v.interactor->EnableRenderOff();  // Qt decides when to paint
    v.interactor->SetPicker(v.picker);

    // VTK asks the window to make its context current and whether it is: answer with Qt's context
    // on its surface (never QOpenGLWidget::makeCurrent, which rebinds Qt's framebuffer).
    v.makeCurrent->SetClientData(this);
    v.makeCurrent->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
        auto* w = static_cast<PointCloudView*>(self);
        if (w->context()) w->context()->makeCurrent(w->context()->surface());
    });
    v.isCurrent->SetClientData(this);
    v.isCurrent->SetCallback([](vtkObject*, unsigned long, void* self, void* call) {
        auto* w = static_cast<PointCloudView*>(self);
        *static_cast<bool*>(call) = w->context() && QOpenGLContext::currentContext() == w->context();
    });
    v.supportsGL->SetCallback([](vtkObject*, unsigned long, void*, void* call) { *static_cast<int*>(call) = 1; });
    v.isDirect->SetCallback([](vtkObject*, unsigned long, void*, void* call) { *static_cast<int*>(call) = 1; });
    v.window->AddObserver(vtkCommand::WindowMakeCurrentEvent, v.makeCurrent);
    v.window->AddObserver(vtkCommand::WindowIsCurrentEvent, v.isCurrent);
    v.window->AddObserver(vtkCommand::WindowSupportsOpenGLEvent, v.supportsGL);
    v.window->AddObserver(vtkCommand::WindowIsDirectEvent, v.isDirect);

    v.pointMapper->SetInputData(v.points);
    v.pointActor->SetMapper(v.pointMapper);
    v.pointActor->GetProperty()->SetPointSize(4);
    v.lineMapper->SetInputData(v.lines);
    v.lineActor->SetMapper(v.lineMapper);
    v.lineActor->GetProperty()->SetLineWidth(2);
    v.boxMapper->SetInputData(v.boxes);
    v.boxActor->SetMapper(v.boxMapper);
    v.boxActor->GetProperty()->SetRepresentationToWireframe();
    for (vtkActor* a : {v.pointActor.Get(), v.lineActor.Get(), v.boxActor.Get()}) v.renderer->AddActor(a);
    v.picker->PickFromListOn();
    v.picker->AddPickList(v.pointActor);
    v.picker->SetTolerance(0.01);
}

PointCloudView::~PointCloudView() {
    makeCurrent();
    vtk_->window->Finalize();
    doneCurrent();
}

void PointCloudView::initializeGL() {
    auto& w = *vtk_->window;
    w.SetMapped(true);
    w.SetIsCurrent(true);
    w.OpenGLInitContext();
}

void PointCloudView::resizeGL(int w, int h) {
    int pw = int(w * devicePixelRatioF()), ph = int(h * devicePixelRatioF());
    vtk_->window->SetSize(pw, ph);
    vtk_->interactor->SetSize(pw, ph);
}

void PointCloudView::paintGL() {
    auto& w = *vtk_->window;
    vtkOpenGLState* state = w.GetState();
    state->Reset();
    state->Push();
    state->vtkglDepthFunc(GL_LEQUAL);  // Qt leaves GL_LESS, VTK expects GL_LEQUAL
    w.SetReadyForRendering(true);
    w.Render();
    w.SetReadyForRendering(false);
    state->Pop();
    // Grabs would come out transparent: make the alpha opaque.
    QOpenGLFunctions* gl = context()->functions();
    gl->glColorMask(GL_FALSE, GL_FALSE, GL_FALSE, GL_TRUE);
    gl->glClearColor(0, 0, 0, 1);
    gl->glClear(GL_COLOR_BUFFER_BIT);
    gl->glColorMask(GL_TRUE, GL_TRUE, GL_TRUE, GL_TRUE);
}

void PointCloudView::setScene(const Scene3D& scene) {
    auto& v = *vtk_;
    {
        vtkNew<vtkPoints> pts;
        vtkNew<vtkCellArray> verts;
        std::vector<QColor> colours;
        for (const auto& p : scene.points) {
            double x[3];
            toVtk(p.position_m, x);
            vtkIdType id = pts->InsertNextPoint(x);
            verts->InsertNextCell(1, &id);
            colours.push_back(p.colour);
        }
        v.points->SetPoints(pts);
        v.points->SetVerts(verts);
        setColours(v.points, colours, false);
        v.points->Modified();
    }
    {
        vtkNew<vtkPoints> pts;
        vtkNew<vtkCellArray> cells;
        std::vector<QColor> colours;
        for (const auto& l : scene.lines) {
            if (l.points_m.size() < 2) continue;
            cells->InsertNextCell(vtkIdType(l.points_m.size()));
            for (const auto& p : l.points_m) {
                double x[3];
                toVtk(p, x);
                cells->InsertCellPoint(pts->InsertNextPoint(x));
            }
            colours.push_back(l.colour);
        }
        v.lines->SetPoints(pts);
        v.lines->SetLines(cells);
        setColours(v.lines, colours, true);
        v.lines->Modified();
    }
    {
        vtkNew<vtkPoints> pts;
        vtkNew<vtkCellArray> cells;
        std::vector<QColor> colours;
        static const int edges[12][2] = {{0, 1}, {1, 3}, {3, 2}, {2, 0}, {4, 5}, {5, 7},
                                         {7, 6}, {6, 4}, {0, 4}, {1, 5}, {2, 6}, {3, 7}};
        for (const auto& b : scene.boxes) {
            vtkIdType base = pts->GetNumberOfPoints();
            for (int k = 0; k < 8; ++k) {
                QVector3D c(k & 1 ? b.max_m.x() : b.min_m.x(), k & 2 ? b.max_m.y() : b.min_m.y(),
                            k & 4 ? b.max_m.z() : b.min_m.z());
                double x[3];
                toVtk(c, x);
                pts->InsertNextPoint(x);
            }
            for (const auto& e : edges) {
                vtkIdType ids[2] = {base + e[0], base + e[1]};
                cells->InsertNextCell(2, ids);
                colours.push_back(b.colour);
            }
        }
        v.boxes->SetPoints(pts);
        v.boxes->SetLines(cells);
        setColours(v.boxes, colours, true);
        v.boxes->Modified();
    }
    if (!cameraSet_ && !scene.points.empty()) resetView();
    update();
}

void PointCloudView::resetView() {
    auto& v = *vtk_;
    vtkCamera* cam = v.renderer->GetActiveCamera();
    // From behind the stereo rig, looking along its axis.
    cam->SetPosition(0, 0.3, 0.6);
    cam->SetFocalPoint(0, 0, -0.7);
    cam->SetViewUp(0, 1, 0);
    v.renderer->ResetCamera();
    cameraSet_ = true;
    update();
}

size_t PointCloudView::pointCount() const { return size_t(vtk_->points->GetNumberOfPoints()); }

int PointCloudView::pick(QPoint at) {
    double dpr = devicePixelRatioF();
    int x = int(at.x() * dpr), y = int((height() - at.y() - 1) * dpr);
    if (!vtk_->picker->Pick(x, y, 0, vtk_->renderer)) return -1;
    return int(vtk_->picker->GetPointId());
}

void PointCloudView::mousePressEvent(QMouseEvent* e) {
    double dpr = devicePixelRatioF();
    auto& i = *vtk_->interactor;
    i.SetEventInformationFlipY(int(e->position().x() * dpr), int(e->position().y() * dpr),
                               e->modifiers() & Qt::ControlModifier, e->modifiers() & Qt::ShiftModifier);
    pressAt_ = e->position().toPoint();
    if (e->button() == Qt::LeftButton) i.InvokeEvent(vtkCommand::LeftButtonPressEvent);
    else if (e->button() == Qt::RightButton) i.InvokeEvent(vtkCommand::RightButtonPressEvent);
    else if (e->button() == Qt::MiddleButton) i.InvokeEvent(vtkCommand::MiddleButtonPressEvent);
    cameraSet_ = true;
    update();
}

void PointCloudView::mouseMoveEvent(QMouseEvent* e) {
    double dpr = devicePixelRatioF();
    vtk_->interactor->SetEventInformationFlipY(int(e->position().x() * dpr), int(e->position().y() * dpr));
    vtk_->interactor->InvokeEvent(vtkCommand::MouseMoveEvent);
    update();
}

void PointCloudView::mouseReleaseEvent(QMouseEvent* e) {
    auto& i = *vtk_->interactor;
    if (e->button() == Qt::LeftButton) i.InvokeEvent(vtkCommand::LeftButtonReleaseEvent);
    else if (e->button() == Qt::RightButton) i.InvokeEvent(vtkCommand::RightButtonReleaseEvent);
    else if (e->button() == Qt::MiddleButton) i.InvokeEvent(vtkCommand::MiddleButtonReleaseEvent);
    update();
    if (e->button() == Qt::LeftButton && (e->position().toPoint() - pressAt_).manhattanLength() < 4)
        if (int index = pick(e->position().toPoint()); index >= 0) emit picked(index);
}

void PointCloudView::wheelEvent(QWheelEvent* e) {
    vtk_->interactor->InvokeEvent(e->angleDelta().y() > 0 ? vtkCommand::MouseWheelForwardEvent
                                                         : vtkCommand::MouseWheelBackwardEvent);
    cameraSet_ = true;
    update();
}

}  // namespace heft::ui
