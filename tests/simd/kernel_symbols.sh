#!/usr/bin/env bash
# Fails when a kernel object compiled for an instruction set (AVX2, AVX-512) defines a symbol the
# linker could share with other objects outside that instruction set's namespaces
# (sphereguard::internal::kernels_<isa> and isa_<isa>, simd/isa.hpp): an inline function of a
# common header emitted there could be picked for a baseline caller and run AVX code on a CPU
# without it. Usage: kernel_symbols.sh ISA "OBJ;OBJ..."  (the objects of one instruction set)
#        kernel_symbols.sh --self-test ISA "OBJ;..."  the same objects under another ISA's name
#                                                     must be refused (negative control)
set -euo pipefail
self_test=0
if [[ "$1" == "--self-test" ]]; then self_test=1; shift; fi
isa="$1"
IFS=';' read -r -a objects <<< "$2"
bad=""
for obj in "${objects[@]}"; do
  # Defined external symbols (text, data, weak, unique), demangled; the personality routine's
  # reference (DW.ref) is data every C++ object with exceptions carries.
  found=$(nm -C --defined-only --extern-only "$obj" | cut -d' ' -f3- |
          grep -v -E "^sphereguard::internal::(kernels|isa)_${isa}::|^DW\.ref\.__gxx_personality_v0$" || true)
  [[ -n "$found" ]] && bad+="$obj:"$'\n'"$found"$'\n'
done
if [[ $self_test -eq 1 ]]; then
  if [[ -z "$bad" ]]; then echo "kernel_symbols: objects under a wrong ISA name were accepted" >&2; exit 1; fi
  echo "kernel_symbols self-test: refused as expected"
  exit 0
fi
if [[ -n "$bad" ]]; then
  printf 'kernel_symbols: %s objects share symbols outside their namespaces:\n%s' "$isa" "$bad" >&2
  exit 1
fi
echo "kernel_symbols: ${#objects[@]} $isa objects define only their own namespaces' symbols"
