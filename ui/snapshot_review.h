#pragma once
// Reviewing a taught object's snapshots before they count: each snapshot's features over its
// image, coloured by label; a click on a feature cycles its label (object -> background -> arm),
// a snapshot can be dropped whole; Save writes every change in one transaction (labels set by the
// operator win over every stage, refinement included), Discard forgets them.
#include <QImage>
#include <QWidget>

#include <cstdint>
#include <map>
#include <set>
#include <string>
#include <vector>

class QLabel;
class QListWidget;
class QPushButton;

namespace heft { struct Snapshot; }

namespace heft::ui {

class SnapshotCanvas;

class SnapshotReview : public QWidget {
    Q_OBJECT
public:
    explicit SnapshotReview(QWidget* parent = nullptr);
    ~SnapshotReview() override;
    // Loads the object's stored snapshots; false (and message()) when it cannot.
    bool load(const QString& database, const QString& object);
    void clear();
    const QString& object() const { return object_; }
    const QString& message() const { return message_; }
    int snapshotCount() const;
    void selectSnapshot(int row);
    int currentSnapshot() const;
    SnapshotCanvas* canvas() const { return canvas_; }
    QListWidget* list() const { return list_; }
    // Edits of the current snapshot (what the clicks and buttons do).
    bool cycleLabelAt(QPointF imagePixel);  // false: no feature there
    void toggleDropCurrent();
    int pendingChanges() const;
    // Writes the pending changes; false (and message()) when the database refused them.
    bool save();
    void discard();
    // The current label of a feature of the current snapshot, edits included.
    int labelOf(int ordinal) const;

signals:
    void saved(QString message);

private:
    void refreshCurrent();
    void refreshThumbnail(int row);
    QString database_, object_, message_;
    std::vector<Snapshot> snapshots_;
    std::vector<QImage> images_;
    std::map<int64_t, std::map<int, int>> labels_;  // snapshot id -> ordinal -> label
    std::set<int64_t> dropped_;
    QListWidget* list_;
    SnapshotCanvas* canvas_;
    QLabel* summary_;
    QPushButton *drop_, *save_, *discard_;
};

// A snapshot's image with its features, fitted to the widget.
class SnapshotCanvas : public QWidget {
    Q_OBJECT
public:
    struct Mark {
        QPointF at;
        int label;
        bool operatorSet;
        QString why;
    };
    explicit SnapshotCanvas(QWidget* parent = nullptr);
    void show(const QImage& image, QSize imageSize, std::vector<Mark> marks, bool dropped);
    QPointF toImage(QPointF widget) const;
    QPointF fromImage(QPointF image) const;
    int markAt(QPointF imagePixel, double reach_px) const;
    QSize sizeHint() const override { return {640, 480}; }

signals:
    void clicked(QPointF imagePixel);

protected:
    void paintEvent(QPaintEvent*) override;
    void mousePressEvent(QMouseEvent* e) override;
    void mouseMoveEvent(QMouseEvent* e) override;

private:
    double scale() const;
    QImage image_;
    QSize imageSize_;
    std::vector<Mark> marks_;
    bool dropped_ = false;
};

}  // namespace heft::ui
