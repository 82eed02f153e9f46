#pragma once
/// \file
/// Classical Ruge–Stüben C/F splitting: a first pass by the measure |S_i^T| and a second
/// pass that gives every strong F–F pair a common C point.

#include <algorithm>
#include <cstdint>
#include <vector>

#include "../../sparse/csr_matrix.hpp"
#include "../strength/strength_graph.hpp"
#include "cf_splitting.hpp"

namespace sphaml::aml {

/// Ruge–Stüben splitting (Ruge & Stüben 1987; Stüben 2001, Sec. 7.1).
///
/// First pass: repeatedly make the undecided point of largest measure λ_i = |S_i^T ∩ U| +
/// 2|S_i^T ∩ F| a C point, the undecided points that depend strongly on it F points, and
/// update the measures. Ties go to the lowest index (params::ties), so a lexicographic
/// lattice coarsens to every other point in each direction (the paper's Table 3 levels).
/// Second pass: for each F point i and strong F neighbour j ∈ D_i^S, j must depend strongly
/// on some point of C_i; if not, j becomes C, or i itself when a second such j appears.
/// This is the property Eq. (27) needs: Σ_{k∈C_i} a_jk ≠ 0 for every j it distributes.
/// Deterministic (serial). Uses only S and Sᵀ, never assumes S symmetric.
struct ruge_stueben_split {
    /// Which of the undecided points of largest measure becomes C next.
    enum class tie_break {
        /// The lowest index (an indexed heap, O(log n) a measure change): a lexicographic
        /// lattice coarsens to every other point in each direction on every level.
        lowest_index,
        /// The one whose measure changed last (bucket lists, O(1) a change, as hypre's and
        /// AMGCL's lists): cheaper, but a lattice coarsens to a skewed pattern.
        last_changed,
    };

    /// Parameters of the Ruge–Stüben splitting.
    struct params {
        /// Run the second pass (off reproduces a first-pass-only splitting for comparison).
        bool second_pass = true;
        /// Which undecided point of largest measure the first pass makes C next.
        tie_break ties = tie_break::lowest_index;
        /// Nothing to check: every value is valid.
        void validate() const {}
    };

    /// The first pass and then, with params::second_pass, the second pass (A itself is not read).
    template <class Scalar, class Index>
    static cf_splitting split(const sparse::csr_matrix<Scalar, Index>& /*a*/, const strength_graph<Index>& g,
                              const params& prm)
    {
        cf_splitting cf = first_pass(g, prm.ties);
        if (prm.second_pass) second_pass(g, cf);
        return cf;
    }

    /// The first pass alone: every point C or F; an F point with strong couplings depends
    /// strongly on at least one C point unless nobody depends on it and it on nobody.
    template <class Index>
    static cf_splitting first_pass(const strength_graph<Index>& g, tie_break ties = tie_break::lowest_index)
    {
        const std::int64_t n = g.size();
        if (ties == tie_break::lowest_index) return first_pass(g, measure_heap<Index>(n));
        std::int64_t max_measure = 0;
        for (std::int64_t i = 0; i < n; ++i) max_measure = std::max(max_measure, g.st_ptr[i + 1] - g.st_ptr[i]);
        return first_pass(g, bucket_queue(n, 2 * max_measure + 2));
    }

private:
    template <class Index, class Queue>
    static cf_splitting first_pass(const strength_graph<Index>& g, Queue queue)
    {
        const std::int64_t n = g.size();
        cf_splitting cf(static_cast<std::size_t>(n), undecided_point);
        // Bucket lists serve the last inserted first: filled from the last index down, they
        // too serve the lowest index first until measures change. The heap is filled upwards,
        // which builds it in O(n).
        for (std::int64_t k = 0; k < n; ++k) {
            const std::int64_t i = Queue::serves_last_inserted ? n - 1 - k : k;
            const std::int64_t measure = g.st_ptr[i + 1] - g.st_ptr[i]; // |S_i^T|
            if (measure == 0 && g.s_ptr[i + 1] == g.s_ptr[i]) cf[i] = fine_point; // no strong couplings at all
            else queue.insert(static_cast<Index>(i), measure);
        }
        for (;;) {
            const std::int64_t i = queue.pop_max_positive();
            if (i < 0) break;
            cf[i] = coarse_point;
            for (auto k = g.st_ptr[i]; k < g.st_ptr[i + 1]; ++k) {
                const auto j = g.st[k];
                if (cf[j] != undecided_point) continue;
                queue.remove(j);
                cf[j] = fine_point;
                for (auto m = g.s_ptr[j]; m < g.s_ptr[j + 1]; ++m) {
                    const auto l = g.s[m];
                    if (cf[l] == undecided_point) queue.change(l, +1);
                }
            }
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
                const auto j = g.s[k];
                if (cf[j] == undecided_point) queue.change(j, -1);
            }
        }
        for (auto& t : cf)
            if (t == undecided_point) t = fine_point; // nobody depends on them
        return cf;
    }

    template <class Index>
    static void second_pass(const strength_graph<Index>& g, cf_splitting& cf)
    {
        const std::int64_t n = g.size();
        std::vector<std::int64_t> marker(static_cast<std::size_t>(n), -1); // marker[k] == i: k ∈ C_i
        for (std::int64_t i = 0; i < n; ++i) {
            if (cf[i] != fine_point) continue;
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k)
                if (cf[g.s[k]] == coarse_point) marker[g.s[k]] = i;
            std::int64_t tentative = -1;
            for (auto k = g.s_ptr[i]; k < g.s_ptr[i + 1]; ++k) {
                const auto j = g.s[k];
                if (cf[j] != fine_point) continue;
                bool covered = false;
                for (auto m = g.s_ptr[j]; m < g.s_ptr[j + 1] && !covered; ++m) covered = marker[g.s[m]] == i;
                if (covered) continue;
                if (tentative >= 0) { // a second uncovered neighbour: i itself becomes C
                    cf[i] = coarse_point;
                    tentative = -1;
                    break;
                }
                tentative = j;
                marker[j] = i;
            }
            if (tentative >= 0) cf[tentative] = coarse_point;
        }
    }

    /// Doubly linked buckets by measure; insert at the head, so the lowest index inserted last
    /// (insertion runs from n−1 down) is served first among equals.
    class bucket_queue {
    public:
        static constexpr bool serves_last_inserted = true;
        bucket_queue(std::int64_t n, std::int64_t buckets)
            : head_(static_cast<std::size_t>(buckets), -1), next_(static_cast<std::size_t>(n), -1),
              prev_(static_cast<std::size_t>(n), -1), key_(static_cast<std::size_t>(n), -1)
        {
        }
        void insert(std::int64_t i, std::int64_t key)
        {
            if (key >= static_cast<std::int64_t>(head_.size())) head_.resize(static_cast<std::size_t>(key) + 1, -1);
            key_[i] = key;
            prev_[i] = -1;
            next_[i] = head_[key];
            if (next_[i] >= 0) prev_[next_[i]] = i;
            head_[key] = i;
            top_ = std::max(top_, key);
        }
        void remove(std::int64_t i)
        {
            const auto key = key_[i];
            if (prev_[i] >= 0) next_[prev_[i]] = next_[i];
            else head_[key] = next_[i];
            if (next_[i] >= 0) prev_[next_[i]] = prev_[i];
            key_[i] = -1;
        }
        void change(std::int64_t i, std::int64_t delta)
        {
            const auto key = key_[i] + delta;
            remove(i);
            insert(i, std::max<std::int64_t>(key, 0));
        }
        /// Index of an item with the largest key > 0, removed; −1 when none is left.
        std::int64_t pop_max_positive()
        {
            while (top_ > 0 && head_[top_] < 0) --top_;
            if (top_ <= 0) return -1;
            const auto i = head_[top_];
            remove(i);
            return i;
        }

    private:
        std::vector<std::int64_t> head_, next_, prev_, key_;
        std::int64_t top_ = 0;
    };

    /// Indexed 4-ary max-heap on (measure, −index): the largest measure first and, among equal
    /// measures, the lowest index, however often a measure changed. A bucket list served
    /// last-changed-first would split a uniform lattice into a skewed pattern whose
    /// interpolation is not exact for linear functions, and the V-cycle factor then grows
    /// with every level (V(2,2) at Np = 1024 uniform: 13 cycles, against 10).
    template <class Index>
    class measure_heap {
    public:
        static constexpr bool serves_last_inserted = false;
        explicit measure_heap(std::int64_t n)
            : pos_(static_cast<std::size_t>(n), Index(-1)), key_(static_cast<std::size_t>(n), 0)
        {
            heap_.reserve(static_cast<std::size_t>(n));
        }
        void insert(Index i, std::int64_t key)
        {
            key_[i] = key;
            pos_[i] = static_cast<Index>(heap_.size());
            heap_.push_back(i);
            up(pos_[i]);
        }
        void remove(Index i)
        {
            const Index p = pos_[i], last = heap_.back();
            heap_.pop_back();
            pos_[i] = Index(-1);
            if (last == i) return;
            heap_[p] = last;
            pos_[last] = p;
            up(p);
            down(pos_[last]);
        }
        void change(Index i, std::int64_t delta)
        {
            key_[i] = std::max<std::int64_t>(key_[i] + delta, 0);
            if (delta > 0) up(pos_[i]);
            else down(pos_[i]);
        }
        /// Index of an item with the largest key > 0, removed; −1 when none is left.
        std::int64_t pop_max_positive()
        {
            if (heap_.empty() || key_[heap_[0]] <= 0) return -1;
            const Index i = heap_[0];
            remove(i);
            return i;
        }

    private:
        static constexpr std::int64_t arity = 4;
        bool before(Index a, Index b) const { return key_[a] > key_[b] || (key_[a] == key_[b] && a < b); }
        void put(std::int64_t p, Index i)
        {
            heap_[p] = i;
            pos_[i] = static_cast<Index>(p);
        }
        void up(std::int64_t p)
        {
            const Index i = heap_[p];
            while (p > 0) {
                const std::int64_t q = (p - 1) / arity;
                if (!before(i, heap_[q])) break;
                put(p, heap_[q]);
                p = q;
            }
            put(p, i);
        }
        void down(std::int64_t p)
        {
            const Index i = heap_[p];
            const auto n = static_cast<std::int64_t>(heap_.size());
            for (;;) {
                const std::int64_t c = arity * p + 1;
                if (c >= n) break;
                std::int64_t best = c;
                for (std::int64_t d = c + 1; d < c + arity && d < n; ++d)
                    if (before(heap_[d], heap_[best])) best = d;
                if (!before(heap_[best], i)) break;
                put(p, heap_[best]);
                p = best;
            }
            put(p, i);
        }
        std::vector<Index> pos_, heap_;
        std::vector<std::int64_t> key_;
    };
};

} // namespace sphaml::aml
