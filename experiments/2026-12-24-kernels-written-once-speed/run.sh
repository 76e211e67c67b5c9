#!/usr/bin/env bash
# A/B speed of two sinew binaries, alternating: before=$1 after=$2
set -eu
cd "$(dirname "$0")/../.."
for i in 1 2 3 4 5; do
  for side in before after; do
    bin=$1; [ $side = after ] && bin=$2
    echo "$side $i $($bin bench --json --threads 1 --repeats 5 | tr -d '\n ')"
  done
done
for i in 1 2; do
  for side in before after; do
    bin=$1; [ $side = after ] && bin=$2
    echo "$side all $i $($bin bench --all --json --threads 1 --repeats 3 | tr -d '\n ')"
  done
done
