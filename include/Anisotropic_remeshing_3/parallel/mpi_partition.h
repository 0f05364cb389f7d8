// Anisotropic_remeshing_3 — the round-1 partition found from what the ranks
// hold (doc/parallel.md, "Distributed input"): rcb_partition's rule
// (parallel/partition.h) on tets spread over the ranks, with collective
// counts, boxes and weight sums (MPI_Allreduce) instead of one sorted list,
// then the tets sent to the rank of their part (part k on rank k mod P).
//
//   Distributed_tets mine = ...;                      // this rank's tets: global ids, centroids, weights
//   std::vector<int> part = distributed_rcb(comm, mine, K);
//   Rank_tets held = exchange_tets(comm, share, part); // the tets of this rank's parts
//
// The cuts are the serial rule's: a set of tets for k parts is cut across
// the longest side of its centroids' box, a tet going to the side holding
// its weight's midpoint (the weight before it, in the order of (centroid
// coordinate, global id), against floor(k/2)/k of the set's). The one
// difference: the weight sums are added rank by rank, not in the sorted
// order, so a tet whose midpoint is within rounding of the target may fall
// on the other side. ar3-mpi checks the result against rank 0's
// rcb_partition and reports it (`distributed_rcb.same_as_serial`, mpi_test).
#ifndef ANISOTROPIC_REMESHING_3_PARALLEL_MPI_PARTITION_H
#define ANISOTROPIC_REMESHING_3_PARALLEL_MPI_PARTITION_H

#include <Anisotropic_remeshing_3/parallel/mpi_adapt.h>

#include <algorithm>
#include <array>
#include <bit>
#include <cstdint>
#include <limits>
#include <vector>

namespace Anisotropic_remeshing_3::mpi {

/// This rank's tets for distributed_rcb: global ids, centroids and weights.
struct Distributed_tets {
  std::vector<std::uint64_t> id;
  std::vector<Vector_3> centroid;
  std::vector<double> weight;
};

namespace mpi_partition_detail {

/// A double's order as an unsigned integer (negatives flipped).
inline std::uint64_t ordered(double x) {
  const std::uint64_t b = std::bit_cast<std::uint64_t>(x);
  return (b >> 63) ? ~b : b | (std::uint64_t(1) << 63);
}

using Key = unsigned __int128;
inline Key key(double c, std::uint64_t id) { return (Key(ordered(c)) << 64) | id; }
inline constexpr Key no_key = ~Key(0);

template <class T>
void allreduce(std::vector<T>& v, MPI_Datatype type, MPI_Op op, MPI_Comm comm) {
  if (!v.empty()) MPI_Allreduce(MPI_IN_PLACE, v.data(), int(v.size()), type, op, comm);
}

}  // namespace mpi_partition_detail

/// The part (0..parts-1) of each of this rank's tets (file comment).
/// Collective: every rank of `comm` calls it with the same `parts`.
inline std::vector<int> distributed_rcb(MPI_Comm comm, const Distributed_tets& mine, int parts) {
  using namespace mpi_partition_detail;
  const std::size_t n = mine.id.size();
  struct Group {
    int first, count;
  };
  std::vector<int> part(n, 0);
  std::vector<int> group(n, 0);  // index into `groups`, -1 when done
  std::vector<Group> groups{{0, std::max(parts, 1)}};
  while (!groups.empty()) {
    const std::size_t g = groups.size();
    // Tet counts, boxes and weights of the groups, over all ranks.
    std::vector<double> count(g, 0.0), total(g, 0.0), lo(3 * g, 1e300), neg_hi(3 * g, 1e300);
    for (std::size_t i = 0; i < n; ++i) {
      if (group[i] < 0) continue;
      const std::size_t k = std::size_t(group[i]);
      count[k] += 1.0;
      for (int a = 0; a < 3; ++a)
        lo[3 * k + a] = std::min(lo[3 * k + a], mine.centroid[i][a]), neg_hi[3 * k + a] = std::min(neg_hi[3 * k + a], -mine.centroid[i][a]);
    }
    allreduce(count, MPI_DOUBLE, MPI_SUM, comm);
    allreduce(lo, MPI_DOUBLE, MPI_MIN, comm);
    allreduce(neg_hi, MPI_DOUBLE, MPI_MIN, comm);
    std::vector<int> axis(g, 0);
    for (std::size_t k = 0; k < g; ++k)
      for (int a = 1; a < 3; ++a)
        if (-neg_hi[3 * k + a] - lo[3 * k + a] > -neg_hi[3 * k + axis[k]] - lo[3 * k + axis[k]]) axis[k] = a;
    // Each group's tets on this rank, sorted by key, with their prefix weights.
    std::vector<std::vector<std::pair<Key, std::size_t>>> keys(g);
    for (std::size_t i = 0; i < n; ++i)
      if (group[i] >= 0) {
        const std::size_t k = std::size_t(group[i]);
        keys[k].push_back({key(mine.centroid[i][axis[k]], mine.id[i]), i});
      }
    std::vector<std::vector<double>> prefix(g);  // prefix[k][j]: the weight of the first j keys
    for (std::size_t k = 0; k < g; ++k) {
      std::sort(keys[k].begin(), keys[k].end());
      prefix[k].assign(keys[k].size() + 1, 0.0);
      for (std::size_t j = 0; j < keys[k].size(); ++j) prefix[k][j + 1] = prefix[k][j] + mine.weight[keys[k][j].second];
      total[k] = prefix[k].back();
    }
    allreduce(total, MPI_DOUBLE, MPI_SUM, comm);
    std::vector<double> target(g);
    for (std::size_t k = 0; k < g; ++k) target[k] = total[k] * double(groups[k].count / 2) / double(groups[k].count);
    // Bisection per group for the smallest key K whose next tet (the first
    // at or after K) is not on the left: the left side is the keys below K.
    std::vector<Key> a(g, 0), b(g, no_key);  // pred(a) true or a = 0; pred(b) false
    for (int iteration = 0; iteration < 128; ++iteration) {
      std::vector<Key> mid(g);
      for (std::size_t k = 0; k < g; ++k) mid[k] = a[k] + (b[k] - a[k]) / 2;
      std::vector<std::uint64_t> hi(g, ~std::uint64_t(0)), low(g, ~std::uint64_t(0));
      std::vector<double> below(2 * g, 0.0);  // per group: the weight below mid; the next tet's weight
      std::vector<std::size_t> at(g);
      for (std::size_t k = 0; k < g; ++k) {
        const auto& kk = keys[k];
        at[k] = std::size_t(std::lower_bound(kk.begin(), kk.end(), std::pair<Key, std::size_t>{mid[k], 0}) - kk.begin());
        below[2 * k] = prefix[k][at[k]];
        if (at[k] < kk.size()) hi[k] = std::uint64_t(kk[at[k]].first >> 64);
      }
      allreduce(hi, MPI_UINT64_T, MPI_MIN, comm);
      for (std::size_t k = 0; k < g; ++k)
        if (at[k] < keys[k].size() && std::uint64_t(keys[k][at[k]].first >> 64) == hi[k])
          low[k] = std::uint64_t(keys[k][at[k]].first);
      allreduce(low, MPI_UINT64_T, MPI_MIN, comm);
      for (std::size_t k = 0; k < g; ++k)
        if (at[k] < keys[k].size() && keys[k][at[k]].first == ((Key(hi[k]) << 64) | low[k]))
          below[2 * k + 1] = mine.weight[keys[k][at[k]].second];
      allreduce(below, MPI_DOUBLE, MPI_SUM, comm);
      for (std::size_t k = 0; k < g; ++k) {
        const bool next_exists = !(hi[k] == ~std::uint64_t(0) && low[k] == ~std::uint64_t(0));
        const bool left = next_exists && below[2 * k] + 0.5 * below[2 * k + 1] < target[k];
        (left ? a[k] : b[k]) = mid[k];
      }
    }
    // The split K = b; the serial rule's fix when a side is empty.
    std::vector<double> left_count(g, 0.0);
    for (std::size_t k = 0; k < g; ++k)
      for (const auto& e : keys[k]) left_count[k] += e.first < b[k] ? 1.0 : 0.0;
    allreduce(left_count, MPI_DOUBLE, MPI_SUM, comm);
    std::vector<std::uint64_t> first_hi(g, ~std::uint64_t(0)), first_low(g, ~std::uint64_t(0)), last_hi(g, 0), last_low(g, 0);
    for (std::size_t k = 0; k < g; ++k)
      if (!keys[k].empty()) {
        first_hi[k] = std::uint64_t(keys[k].front().first >> 64), last_hi[k] = std::uint64_t(keys[k].back().first >> 64);
      }
    allreduce(first_hi, MPI_UINT64_T, MPI_MIN, comm);
    allreduce(last_hi, MPI_UINT64_T, MPI_MAX, comm);
    for (std::size_t k = 0; k < g; ++k)
      for (const auto& e : keys[k]) {
        if (std::uint64_t(e.first >> 64) == first_hi[k]) first_low[k] = std::min(first_low[k], std::uint64_t(e.first));
        if (std::uint64_t(e.first >> 64) == last_hi[k]) last_low[k] = std::max(last_low[k], std::uint64_t(e.first));
      }
    allreduce(first_low, MPI_UINT64_T, MPI_MIN, comm);
    allreduce(last_low, MPI_UINT64_T, MPI_MAX, comm);
    std::vector<Group> next;
    std::vector<int> left_group(g, -1), right_group(g, -1);
    for (std::size_t k = 0; k < g; ++k) {
      if (groups[k].count == 1 || count[k] < 2.0) continue;  // done: every tet in part `first`
      if (left_count[k] == 0.0) b[k] = ((Key(first_hi[k]) << 64) | first_low[k]) + 1;
      if (left_count[k] == count[k]) b[k] = (Key(last_hi[k]) << 64) | last_low[k];
      const int l = groups[k].count / 2;
      left_group[k] = int(next.size()), next.push_back({groups[k].first, l});
      right_group[k] = int(next.size()), next.push_back({groups[k].first + l, groups[k].count - l});
    }
    for (std::size_t k = 0; k < g; ++k)
      for (const auto& e : keys[k]) {
        const std::size_t i = e.second;
        if (left_group[k] < 0) {
          part[i] = groups[k].first, group[i] = -1;
        } else {
          group[i] = e.first < b[k] ? left_group[k] : right_group[k];
        }
      }
    groups = std::move(next);
  }
  return part;
}

/// Tets sent to the rank of their part: global id, part, 0-based global
/// vertex ids, ref, and the four vertices' coordinates (so the receiver needs
/// no other read).
struct Rank_tets {
  std::vector<std::uint64_t> id;
  std::vector<int> part;
  std::vector<std::array<std::uint64_t, 4>> vertices;
  std::vector<int> refs;
  std::vector<std::array<double, 12>> points;
  std::vector<std::array<int, 4>> point_refs;  ///< the four vertices' refs
};

/// Sends each tet of `mine` (its part in `part`) to rank part mod P; returns
/// the tets of this rank's parts, in increasing global id. Collective.
inline Rank_tets exchange_tets(MPI_Comm comm, const Rank_tets& mine) {
  const int ranks = size_of(comm), rank = rank_of(comm);
  std::vector<Byte_writer> out(static_cast<std::size_t>(ranks));
  std::vector<std::vector<std::size_t>> of(static_cast<std::size_t>(ranks));
  for (std::size_t i = 0; i < mine.id.size(); ++i) of[std::size_t(mine.part[i] % ranks)].push_back(i);
  Rank_tets held;
  auto add = [&held](Byte_reader& in) {
    const auto id = in.get_vector<std::uint64_t>();
    const auto part = in.get_vector<int>();
    const auto v = in.get_vector<std::array<std::uint64_t, 4>>();
    const auto r = in.get_vector<int>();
    const auto p = in.get_vector<std::array<double, 12>>();
    const auto pr = in.get_vector<std::array<int, 4>>();
    held.point_refs.insert(held.point_refs.end(), pr.begin(), pr.end());
    held.id.insert(held.id.end(), id.begin(), id.end()), held.part.insert(held.part.end(), part.begin(), part.end());
    held.vertices.insert(held.vertices.end(), v.begin(), v.end()), held.refs.insert(held.refs.end(), r.begin(), r.end());
    held.points.insert(held.points.end(), p.begin(), p.end());
  };
  for (int r = 0; r < ranks; ++r) {
    Rank_tets t;
    for (std::size_t i : of[std::size_t(r)]) {
      t.id.push_back(mine.id[i]), t.part.push_back(mine.part[i]), t.vertices.push_back(mine.vertices[i]);
      t.refs.push_back(mine.refs[i]), t.points.push_back(mine.points[i]), t.point_refs.push_back(mine.point_refs[i]);
    }
    Byte_writer& w = out[std::size_t(r)];
    w.put_vector(t.id), w.put_vector(t.part), w.put_vector(t.vertices), w.put_vector(t.refs), w.put_vector(t.points);
    w.put_vector(t.point_refs);
  }
  // Rank by rank: send to every other (non-blocking), receive from every other.
  std::vector<MPI_Request> requests;
  std::vector<std::uint64_t> sizes(static_cast<std::size_t>(ranks));
  for (int r = 0; r < ranks; ++r) {
    if (r == rank) continue;
    sizes[std::size_t(r)] = out[std::size_t(r)].bytes().size();
    requests.emplace_back();
    MPI_Isend(&sizes[std::size_t(r)], 1, MPI_UINT64_T, r, mpi_detail::tag_exchange, comm, &requests.back());
    requests.emplace_back();
    MPI_Isend(out[std::size_t(r)].bytes().data(), int(sizes[std::size_t(r)]), MPI_CHAR, r, mpi_detail::tag_exchange + 1, comm,
              &requests.back());
  }
  for (int r = 0; r < ranks; ++r) {
    if (r == rank) {
      Byte_reader in(out[std::size_t(r)].bytes());
      add(in);
      continue;
    }
    std::uint64_t size = 0;
    MPI_Recv(&size, 1, MPI_UINT64_T, r, mpi_detail::tag_exchange, comm, MPI_STATUS_IGNORE);
    std::vector<char> bytes(static_cast<std::size_t>(size));
    MPI_Recv(bytes.data(), int(size), MPI_CHAR, r, mpi_detail::tag_exchange + 1, comm, MPI_STATUS_IGNORE);
    Byte_reader in(bytes);
    add(in);
  }
  MPI_Waitall(int(requests.size()), requests.data(), MPI_STATUSES_IGNORE);
  // In increasing global id (the shares came in rank order, each increasing).
  std::vector<std::size_t> order(held.id.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](std::size_t x, std::size_t y) { return held.id[x] < held.id[y]; });
  Rank_tets sorted;
  for (std::size_t i : order) {
    sorted.id.push_back(held.id[i]), sorted.part.push_back(held.part[i]), sorted.vertices.push_back(held.vertices[i]);
    sorted.refs.push_back(held.refs[i]), sorted.points.push_back(held.points[i]);
    sorted.point_refs.push_back(held.point_refs[i]);
  }
  return sorted;
}

}  // namespace Anisotropic_remeshing_3::mpi

#endif
