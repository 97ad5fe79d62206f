#!/usr/bin/env bash
# Run one peer code on one benchmark scene with exactly the shared start state, and print
#   PEER <code> <scene> <ranks> <particle-steps/s> <loop s> <neighbour builds>
# usage: run_peer.sh CODE SCENE NP STATE_DIR   (CODE: liggghts | lammps; SCENE: static_bed | hsbr)
# STATE_DIR holds bed_static.data and spun_hsbr.data (gmix bench scenes unpacks them there).
# Installs the Debian package when missing (apt-get; root or sudo). The peers' own inputs come
# from GMIX_PEERS_DIR (the peers' folder, which gmix bench scenes sets from --data), copied to a writable
# folder; NWARM / NMEAS (untimed / timed steps) are passed through.
set -euo pipefail
code=$1 scene=$2 np=$3 state=$4
peers=${GMIX_PEERS_DIR:-}
[ -n "$peers" ] || { echo "run_peer: set GMIX_PEERS_DIR to the peers' folder (gmix bench scenes --data DIR does)" >&2; exit 2; }
[ -d "$peers/$code" ] || { echo "run_peer: no peer inputs in $peers/$code" >&2; exit 2; }
bin=$([ "$code" = liggghts ] && echo liggghts || echo lmp)
if ! command -v "$bin" >/dev/null 2>&1 || ! command -v mpirun >/dev/null 2>&1; then
  sudo=$([ "$(id -u)" = 0 ] && echo "" || echo sudo)
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y --no-install-recommends "$code" openmpi-bin >/dev/null
fi
work=$state/peer-work
mkdir -p "$work"
rm -rf "$work/peers" && cp -r "$peers" "$work/peers" && chmod -R u+w "$work/peers"
ln -sf "$state/bed_static.data" "$work/settled_static.data"
ln -sf "$state/spun_hsbr.data" "$work/spun_hsbr.data"
cp "$peers/data/spun_hsbr.angle" "$work/spun_hsbr.angle"
mode=$([ "$scene" = hsbr ] && echo "hsbr $np 1 40" || echo "static $np 1")
export WORK=$work NWARM=${NWARM:-200} NMEAS=${NMEAS:-2000}
bash "$work/peers/$code/run_$code.sh" $mode > "$work/$code.out" 2>&1 || { tail -5 "$work/$code.out" >&2; exit 1; }
line=$(grep -E ",(LIGGGHTS|LAMMPS)," "$work/$code.out" | tail -1)
IFS=, read -r file c procs steps atoms loop pss nb rest <<<"$line"
echo "PEER $code $scene $procs $pss $loop $nb"
