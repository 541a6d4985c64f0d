// Parts of a checkpoint, the unit in which a decomposed run (issue 16) moves state between ranks:
// some particles (every per-particle array's rows for them: state, wall histories, films, the
// neighbour reference positions) and some contact slots (every per-slot history row) keyed by the
// ids of their two particles rather than by storage index. Host only, no communication: pack() and
// unpack() turn a piece into bytes for src/parallel/comm.hpp, assemble() makes pieces from many
// ranks into one storage (a Checkpoint that Simulation::restore accepts). The kind of each
// checkpoint key (per particle, per slot, list structure, scalar) is io/id_order.hpp's
// checkpointRows, so a key added there and forgotten here is refused, never passed through.
#pragma once
#include <cstdint>
#include <vector>

#include "checkpoint.hpp"
#include "parallel/comm.hpp"

namespace dem {

struct Piece {
  Checkpoint rows;                       ///< per-particle and per-slot keys only (no lists, no scalars)
  std::vector<std::int64_t> id;          ///< the particles' ids, one per particle row
  std::vector<std::uint8_t> owned;       ///< 1: the receiver owns the particle, 0: a ghost
  std::vector<std::int64_t> first, second;  ///< the slots' particle ids, one pair per slot row
};

/// The piece of `c` (a checkpoint as Simulation::save writes it) with particle rows `rows` (owned
/// flags `owned`, one each) and slot rows `slots`, in the given order.
Piece extractPiece(const Checkpoint& c, const std::vector<std::int64_t>& rows, const std::vector<std::uint8_t>& owned,
                   const std::vector<std::int64_t>& slots);

Bytes packPiece(const Piece& p);
/// Throws std::runtime_error on a truncated or malformed buffer.
Piece unpackPiece(const Bytes& b);

/// One storage from pieces: particles once each (by id; the first piece that has one decides
/// whether it is owned), the owned ones first, each part by increasing id; the slots whose two
/// particles are both present, once each (by their id pair), in rows by `first` and by the id of
/// `second` within a row, the transposed index by the id of `first`: the order the engine's own
/// detection gives (kernels/contact_detection.hpp). Scalars (time, step, walls, model, ...) come
/// from `like`. `n_owned` receives the number of owned particles.
Checkpoint assemblePieces(const std::vector<Piece>& pieces, const Checkpoint& like, std::int64_t& n_owned);

}  // namespace dem
