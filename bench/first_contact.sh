#!/bin/sh
# The first contact under load (docs/devices.md, "Discovery"): PAIRS slave-and-run pairs at once,
# each on a domain of its own, ROUNDS rounds each: a slave (streaming force at 500 Hz) started and
# at once a run of a program that only prints (its first contact: the announcements, `start`, every
# actuator's pose), then the slave ended. Prints each failed round's message, then the rounds, the
# failures and the slowest run. Run it in a network namespace of its own (`unshare -n`, loopback up)
# with the machine loaded, e.g. beside a build.
#   bench/first_contact.sh SLP SOURCE_DIR [PAIRS [ROUNDS [FIRST_DOMAIN]]]
set -u
slp=$1 source=$2 pairs=${3:-4} rounds=${4:-50} first=${5:-60}
cells=$source/definitions/layup
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
printf 'USE TASK "%s"\nUSE STATES "%s"\nUSE POSITIONS "%s"\nPRINT "hello"\n' \
  "$cells/layup.itask" "$cells/layup.states" "$cells/layup.pos" >"$work/p.slp"
pair() {
  domain=$1
  for round in $(seq 1 "$rounds"); do
    "$slp" slave --task "$cells/layup.itask" --states "$cells/layup.states" --positions "$cells/layup.pos" \
      --domain "$domain" --stream force 500 2>/dev/null &
    slave=$!
    start=$(date +%s%N)
    "$slp" run "$work/p.slp" --devices dds --domain "$domain" >"$work/out.$domain" 2>&1
    status=$?
    end=$(date +%s%N)
    kill "$slave"
    wait "$slave"
    echo "$status $(((end - start) / 1000000)) $(tr '\n' ' ' <"$work/out.$domain")" >>"$work/rounds.$domain"
  done
}
for i in $(seq 0 $((pairs - 1))); do pair $((first + i)) & done
wait
cat "$work"/rounds.* >"$work/all"
grep -v '^0 ' "$work/all"
echo "rounds $(wc -l <"$work/all"), failed $(grep -vc '^0 ' "$work/all"), slowest run $(sort -k2 -n "$work/all" | tail -1 | cut -d' ' -f2) ms"
