#!/usr/bin/env bash
# The library's headers include only downward (doc/design.md, "Layers"):
# every header of include/Anisotropic_remeshing_3/ has a layer in the table
# below, and may include headers of its own layer or lower ones only. io/ is
# beside the engine: its headers include only the vocabulary, the mesh data
# and the metric fields' data types (layer 3) and other io/ headers, and only
# headers of layer 6 or higher (the boundary layers' prism files, the
# drivers, jobs/) include them. A header missing from the table fails too, so
# a new header gets a layer when it is written.
# Usage: include_layers_test.sh AR3 SOURCE_DIR WORK_DIR (AR3 and WORK_DIR unused)
# or: include_layers_test.sh - DIRECTORY_OF_HEADERS (to check another tree).
set -euo pipefail
root=$2/include/Anisotropic_remeshing_3
[[ -d $2/include/Anisotropic_remeshing_3 ]] || root=$2
[[ -d $root ]] || { echo "include_layers_test: no directory $root" >&2; exit 1; }

# PATTERN LAYER CEILING: a header matching PATTERN (a shell pattern on its path
# under include/Anisotropic_remeshing_3/, first match wins) is in LAYER and
# may include headers of layers up to CEILING (its own layer but for io/).
table='
error.h                   0 0
Metric_3.h                0 0
mesh_data.h               0 0
mesh_vocabulary.h         0 0
predicates.h              0 0
text_format.h             0 0
quadrature.h              0 0
metric_fields/location_hint.h 0 0
concepts.h                1 1
mesh_tables.h             2 2
boundary_classification.h 2 2
Tet_mesh_3.h              2 2
backends/*                2 2
geometry/*                3 3
metric_fields/*           3 3
interpolation_error.h     3 3
solution_interpolation.h  3 3
statistics.h              3 3
validity.h                3 3
operators/*               4 4
adapt_parameters.h        5 5
adapt.h                   5 5
parallel/mpi_driver.h     7 7
parallel/*                6 6
adapt_cycles.h            6 6
progress.h                6 6
adaptive_loop.h           6 6
boundary_layers.h         6 6
boundary_layers/*         6 6
io/*                      6 3
plot.h                    7 7
jobs/*                    7 7
'

cd "$root"
headers=$(find . -name '*.h' | sed 's|^\./||' | sort)
includes=$(grep -Hn '^[[:space:]]*#[[:space:]]*include[[:space:]]*[<"]Anisotropic_remeshing_3/' $headers || true)
# One awk: the table, then the headers, then their includes (FILE:LINE:TEXT).
awk -v table="$table" -v headers="$headers" '
  BEGIN {
    n = split(table, rows, "\n")
    for (i = 1; i <= n; ++i) {
      if (split(rows[i], f, " ") != 3) continue
      ++patterns; pattern[patterns] = f[1]; player[patterns] = f[2]; pceiling[patterns] = f[3]
    }
    count = split(headers, h, "\n")
    for (i = 1; i <= count; ++i) {
      for (k = 1; k <= patterns; ++k) {
        p = pattern[k]
        if (p == h[i] || (p ~ /\/\*$/ && index(h[i], substr(p, 1, length(p) - 1)) == 1)) {
          layer[h[i]] = player[k]; ceiling[h[i]] = pceiling[k]; break
        }
      }
      if (!(h[i] in layer)) {
        print "include_layers_test: " h[i] " has no layer (add it to the table in test/include_layers_test.sh and doc/design.md)" > "/dev/stderr"
        ++failures
      }
    }
  }
  {
    header = $0; sub(/:.*/, "", header)
    number = $0; sub(/^[^:]*:/, "", number); sub(/:.*/, "", number)
    included = $0; sub(/.*Anisotropic_remeshing_3\//, "", included); sub(/[>"].*/, "", included)
    if (!(header in layer) || !(included in layer)) next
    if (header ~ /^io\// && included ~ /^io\//) next  # io/ headers include each other
    if (layer[included] + 0 > ceiling[header] + 0) {
      print "include_layers_test: " header ":" number " (layer " layer[header] ") includes " included " (layer " layer[included] "): an upward include" > "/dev/stderr"
      ++failures
    }
  }
  END {
    if (failures > 0) { print "include_layers_test: " failures " failure(s)" > "/dev/stderr"; exit 1 }
    print "include_layers_test: " count " headers, every include downward"
  }' <<< "$includes"
