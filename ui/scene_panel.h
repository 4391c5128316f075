#pragma once
// The 3D view's dock: the feature positions of the live frame (or an object's model, until the
// next start), a legend of its colours, and what is known about a point clicked in it.
#include <QString>
#include <QVector3D>
#include <QWidget>

#include <memory>
#include <vector>

class QLabel;

namespace heft { struct RecognitionParams; }

namespace heft::ui {

class PointCloudView;
struct LiveFrame;

class ScenePanel : public QWidget {
    Q_OBJECT
public:
    explicit ScenePanel(QWidget* parent = nullptr);
    PointCloudView* cloud() const { return cloud_; }
    QLabel* pickLabel() const { return pickInfo_; }
    // A live frame's scene (with the gripper's path so far), unless a model is shown.
    void showFrame(const std::shared_ptr<const LiveFrame>& frame, const std::vector<QVector3D>& gripperPath);
    void showLive();  // back from a model: the live scene's view, colours and legend
    // `object`'s all-aspect model in its own frame; its summary, heft::Error when it cannot be shown.
    QString showModel(const QString& database, const QString& object, const RecognitionParams& params);
    QString describePoint(int index) const;  // of the last frame shown
    const std::shared_ptr<const LiveFrame>& lastFrame() const { return lastFrame_; }

private:
    static QString liveLegend();
    PointCloudView* cloud_;
    QLabel *legend_, *pickInfo_;
    std::shared_ptr<const LiveFrame> lastFrame_;
    bool modelShown_ = false;
};

}  // namespace heft::ui
