#pragma once
// A column of per-row values that is either owned (a vector, as built from the database) or a
// view of memory that someone else keeps alive (a mapped feature store's section): opening a
// library of a million features then copies none of its columns, and only the pages a search
// touches are read. Reading is the same either way (operator[], const only); the first change
// to a viewed column (mut, push_back, ...) copies it into its own vector (copy on write), so a
// writer never writes into a read-only mapping.
#include <algorithm>
#include <cstddef>
#include <initializer_list>
#include <span>
#include <utility>
#include <vector>

namespace heft {

template <class T>
class Column {
public:
    Column() = default;
    Column(std::vector<T> values) : owned_(std::move(values)) {}  // NOLINT: a vector is a column
    Column(std::initializer_list<T> values) : owned_(values) {}

    // A view of `size` values at `data`, which must outlive every copy of the column.
    static Column view(const T* data, size_t size) {
        Column c;
        c.view_ = data, c.viewSize_ = size;
        return c;
    }
    bool viewed() const { return view_ != nullptr; }

    size_t size() const { return view_ ? viewSize_ : owned_.size(); }
    bool empty() const { return size() == 0; }
    const T* data() const { return view_ ? view_ : owned_.data(); }
    const T& operator[](size_t i) const { return data()[i]; }
    const T* begin() const { return data(); }
    const T* end() const { return data() + size(); }
    const T& back() const { return data()[size() - 1]; }
    operator std::span<const T>() const { return {data(), size()}; }  // NOLINT: read as a span

    // A value to change: a viewed column is copied first. Named, so that no read through a
    // non-const column copies a mapped one by accident (reads use the const operator[]).
    T& mut(size_t i) { return own()[i]; }
    void push_back(const T& v) { own().push_back(v); }
    template <class... A>
    T& emplace_back(A&&... a) { return own().emplace_back(std::forward<A>(a)...); }
    void reserve(size_t n) { own().reserve(n); }
    void resize(size_t n) { own().resize(n); }
    void resize(size_t n, const T& v) { own().resize(n, v); }
    void assign(size_t n, const T& v) { view_ = nullptr, owned_.assign(n, v); }
    void clear() { view_ = nullptr, owned_.clear(); }
    // The values as a vector of its own (copied out of a view).
    std::vector<T>& own() {
        if (view_) owned_.assign(view_, view_ + viewSize_), view_ = nullptr;
        return owned_;
    }
    std::vector<T> toVector() const { return std::vector<T>(begin(), end()); }
    friend bool operator==(const Column& a, const Column& b) { return std::equal(a.begin(), a.end(), b.begin(), b.end()); }

private:
    std::vector<T> owned_;
    const T* view_ = nullptr;
    size_t viewSize_ = 0;
};

}  // namespace heft
