#include "ui/param_delegate.h"

#include "core/params.h"

#include <QComboBox>
#include <QLineEdit>

#include <algorithm>

namespace heft::ui {

namespace {
// The parameter's full name, kept in column 0's user data by the settings panel.
std::string nameAt(const QModelIndex& index) { return index.siblingAtColumn(0).data(Qt::UserRole).toString().toStdString(); }
}  // namespace

ParamDelegate::ParamDelegate(const ParamSet& registry, QObject* parent) : QStyledItemDelegate(parent), registry_(registry) {}

QWidget* ParamDelegate::createEditor(QWidget* parent, const QStyleOptionViewItem& option, const QModelIndex& index) const {
    std::string name = nameAt(index);
    if (name.empty() || !registry_.has(name)) return QStyledItemDelegate::createEditor(parent, option, index);
    const ParamInfo& p = registry_.info(name);
    const ParamLimits& l = p.limits;
    if (p.type == "bool" || !l.choices.empty()) {
        auto* box = new QComboBox(parent);
        if (p.type == "bool") box->addItems({"true", "false"});
        for (const auto& c : l.choices) box->addItem(QString::fromStdString(c));
        box->setSizeAdjustPolicy(QComboBox::AdjustToContents);
        return box;
    }
    if (p.type == "integer" || p.type == "real") {
        auto* edit = new QLineEdit(parent);
        const QString allowed = QString::fromStdString(l.describe());
        edit->setPlaceholderText(allowed);
        edit->setToolTip(allowed.isEmpty() ? QString() : tr("%1 (a value outside is refused, not changed)").arg(allowed));
        return edit;
    }
    return QStyledItemDelegate::createEditor(parent, option, index);
}

void ParamDelegate::setEditorData(QWidget* editor, const QModelIndex& index) const {
    QString text = index.data(Qt::EditRole).toString();
    if (auto* box = qobject_cast<QComboBox*>(editor)) box->setCurrentText(text);
    else if (auto* edit = qobject_cast<QLineEdit*>(editor)) edit->setText(text);  // the registry's own text
    else QStyledItemDelegate::setEditorData(editor, index);
}

void ParamDelegate::setModelData(QWidget* editor, QAbstractItemModel* model, const QModelIndex& index) const {
    QString before = index.data(Qt::EditRole).toString();
    QString after;
    if (auto* box = qobject_cast<QComboBox*>(editor)) after = box->currentText();
    else if (auto* edit = qobject_cast<QLineEdit*>(editor)) after = edit->text().trimmed();
    else return QStyledItemDelegate::setModelData(editor, model, index);
    if (after != before) model->setData(index, after);  // what was typed, as typed: the registry judges it
}

void ParamDelegate::updateEditorGeometry(QWidget* editor, const QStyleOptionViewItem& option, const QModelIndex& index) const {
    QStyledItemDelegate::updateEditorGeometry(editor, option, index);
    // A narrow value column must not cut a choice box to "pa": it is as wide as its longest choice.
    if (auto* box = qobject_cast<QComboBox*>(editor)) {
        QRect r = editor->geometry();
        r.setWidth(std::max(r.width(), box->sizeHint().width()));
        editor->setGeometry(r);
    }
}

}  // namespace heft::ui
