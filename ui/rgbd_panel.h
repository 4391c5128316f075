#pragma once
// The RGB-D teaching path in the window (paper 2): capture the table top with the RGB-D rig, see
// the extracted clusters coloured over the high-resolution image, name each one, and learn the
// named ones into the same object database the manipulation path fills; or recognise every
// cluster with what the database holds. Captures and features run off the GUI thread.
#include "core/rgbd/rgbd_pipeline.h"

#include <QImage>
#include <QWidget>

#include <atomic>
#include <memory>

class QLabel;
class QPushButton;
class QSpinBox;
class QTableWidget;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class RgbdPanel : public QWidget {
    Q_OBJECT
public:
    RgbdPanel(hw::Settings& settings, QWidget* parent = nullptr);
    ~RgbdPanel() override;
    // A capture of the simulated rig: object k alone (a training view), or a cluttered scene.
    void captureSimulatedObject(int k);
    void captureSimulatedScene(int scene, int objects);
    bool busy() const { return busy_; }
    int clusterCount() const;
    void setClusterName(int row, const QString& name);
    // Learns every named cluster into the database; returns how many, -1 with message() on failure.
    int learnNamed(const QString& database);
    // Names every cluster with the database's RGB-D objects; false with message() on failure.
    bool recognize(const QString& database);
    QString recognizedAs(int row) const;
    const QImage& overlay() const { return overlay_; }
    const QString& message() const { return message_; }
    void setDatabase(const QString& path) { database_ = path; }

signals:
    void messageChanged(QString message);
    void objectsLearned(int count);

private:
    void startCapture(std::function<RgbdFrame(std::string&)> make);
    void showSegmentation();
    void say(const QString& m);
    hw::Settings& settings_;
    QString database_, message_;
    QSpinBox *object_, *scene_, *count_;
    QPushButton *captureObject_, *captureScene_, *learn_, *recognize_;
    QLabel* view_;
    QTableWidget* table_;
    QImage overlay_;
    std::shared_ptr<RgbdFrame> frame_;
    std::shared_ptr<RgbdSegmentation> segmentation_;
    std::vector<int> rowSegment_;  // table row -> segment index
    std::atomic<bool> busy_{false};
};

}  // namespace heft::ui
