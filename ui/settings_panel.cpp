#include "ui/settings_panel.h"

#include "core/error.h"
#include "hw/settings.h"
#include "ui/param_delegate.h"

#include <QHeaderView>
#include <QSettings>
#include <QTreeWidget>
#include <QVBoxLayout>

#include <map>

namespace heft::ui {

namespace {
constexpr int kValueColumn = 1;
}

void SettingsPanel::restoreSaved(hw::Settings& settings) {
    QSettings saved;
    saved.beginGroup("parameters");
    for (const QString& key : saved.childKeys()) {
        QString value = saved.value(key).toString();
        try {
            settings.registry().set(key.toStdString(), value.toStdString());
            QString current = QString::fromStdString(settings.registry().currentName(key.toStdString()));
            if (current != key) saved.remove(key), saved.setValue(current, value);  // renamed: kept under its new name
        } catch (const Error&) {
            saved.remove(key);  // a parameter removed or a value no longer valid: forget it
        }
    }
}

SettingsPanel::SettingsPanel(hw::Settings& settings, QWidget* parent) : QWidget(parent), settings_(settings) {
    auto* layout = new QVBoxLayout(this);
    tree_ = new QTreeWidget(this);
    tree_->setColumnCount(4);
    tree_->setHeaderLabels({tr("Parameter"), tr("Value"), tr("Unit"), tr("Description")});
    tree_->header()->setSectionResizeMode(QHeaderView::ResizeToContents);
    // Only the value is editable (double-click it).
    tree_->setEditTriggers(QAbstractItemView::NoEditTriggers);
    tree_->setItemDelegateForColumn(kValueColumn, new ParamDelegate(settings_.registry(), tree_));
    connect(tree_, &QTreeWidget::itemDoubleClicked, this, [this](QTreeWidgetItem* item, int column) {
        if (column == kValueColumn && item->parent()) tree_->editItem(item, kValueColumn);
    });
    layout->addWidget(tree_);
    filling_ = true;
    std::map<std::string, QTreeWidgetItem*> groups;
    for (const auto& p : settings_.registry().list()) {
        std::string group = p.name.substr(0, p.name.find('.'));
        auto& g = groups[group];
        if (!g) {
            g = new QTreeWidgetItem(tree_, {QString::fromStdString(group)});
            g->setFirstColumnSpanned(true);
        }
        auto* item = new QTreeWidgetItem(g, {QString::fromStdString(p.name.substr(group.size() + 1)),
                                             QString::fromStdString(settings_.registry().get(p.name)),
                                             QString::fromStdString(p.unit), QString::fromStdString(p.description)});
        item->setData(0, Qt::UserRole, QString::fromStdString(p.name));
        QString tip = tr("default: %1").arg(QString::fromStdString(p.defaultValue));
        if (std::string allowed = p.limits.describe(); !allowed.empty()) tip += tr("; allowed: %1").arg(QString::fromStdString(allowed));
        item->setToolTip(kValueColumn, tip);
        item->setFlags(item->flags() | Qt::ItemIsEditable);
    }
    filling_ = false;
    connect(tree_, &QTreeWidget::itemChanged, this, &SettingsPanel::onChanged);
}

void SettingsPanel::onChanged(QTreeWidgetItem* item, int column) {
    if (filling_ || column != kValueColumn) return;
    std::string name = item->data(0, Qt::UserRole).toString().toStdString();
    if (name.empty()) return;
    std::string value = item->text(kValueColumn).toStdString();
    try {
        settings_.registry().set(name, value);
        QSettings().setValue("parameters/" + QString::fromStdString(name), QString::fromStdString(value));
        emit changed(QString::fromStdString(name));
    } catch (const Error& e) {
        filling_ = true;
        item->setText(kValueColumn, QString::fromStdString(settings_.registry().get(name)));
        filling_ = false;
        emit refused(QString::fromStdString(e.what()));
    }
}

}  // namespace heft::ui
