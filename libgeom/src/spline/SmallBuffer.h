#pragma once
// A scratch array on the stack for the common small sizes (degree <= 15 splines), on the heap
// beyond: the evaluation hot paths allocate nothing per call for ordinary degrees.
#include <algorithm>
#include <array>
#include <cstddef>
#include <vector>

namespace isolab::geom::detail {

template <class T, std::size_t N>
class SmallBuffer {
public:
    explicit SmallBuffer(std::size_t n, T fill = T{}) : m_size(n) {
        if (n > N) {
            m_heap.assign(n, fill);
            m_data = m_heap.data();
        } else {
            std::fill_n(m_inline.begin(), n, fill);  // only the n used: the hot paths need a few of N
            m_data = m_inline.data();
        }
    }
    SmallBuffer(const SmallBuffer&) = delete;
    SmallBuffer& operator=(const SmallBuffer&) = delete;

    T& operator[](std::size_t i) { return m_data[i]; }
    const T& operator[](std::size_t i) const { return m_data[i]; }
    T* data() { return m_data; }
    std::size_t size() const { return m_size; }

private:
    std::array<T, N> m_inline;
    std::vector<T> m_heap;
    T* m_data = nullptr;
    std::size_t m_size = 0;
};

/// Basis-function scratch for degree <= 15 without allocation.
inline constexpr std::size_t kStackOrder = 16;

}  // namespace isolab::geom::detail
