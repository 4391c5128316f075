#pragma once
// Editors for the settings tree made from each parameter's type and limits (core/params.h): a
// combo box for choices and booleans, a spin box bounded by the range for numbers. The registry
// still has the last word (open bounds, rules between parameters) when the value is committed.
#include <QStyledItemDelegate>

namespace heft { class ParamSet; }

namespace heft::ui {

class ParamDelegate : public QStyledItemDelegate {
    Q_OBJECT
public:
    ParamDelegate(const ParamSet& registry, QObject* parent = nullptr);
    QWidget* createEditor(QWidget* parent, const QStyleOptionViewItem& option, const QModelIndex& index) const override;
    void setEditorData(QWidget* editor, const QModelIndex& index) const override;
    void setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const override;

private:
    const ParamSet& registry_;
};

}  // namespace heft::ui
