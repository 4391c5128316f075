#pragma once
// Every parameter of the registry, grouped by stage, with its unit and description; edits are
// checked by the registry (a bad value is refused with its message) and persist in QSettings.
#include <QWidget>

class QTreeWidget;
class QTreeWidgetItem;

namespace heft::hw { struct Settings; }

namespace heft::ui {

class SettingsPanel : public QWidget {
    Q_OBJECT
public:
    SettingsPanel(hw::Settings& settings, QWidget* parent = nullptr);
    // Applies the values saved by earlier runs (before the command line's --set).
    static void restoreSaved(hw::Settings& settings);
    QTreeWidget* tree() const { return tree_; }

signals:
    void refused(QString message);
    void changed(QString name);  // a value the registry took

private:
    void onChanged(QTreeWidgetItem* item, int column);
    hw::Settings& settings_;
    QTreeWidget* tree_ = nullptr;
    bool filling_ = false;
};

}  // namespace heft::ui
