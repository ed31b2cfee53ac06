# The answer check's comparison, shared by scripts/answer.sh and scripts/stub_proof.sh:
#   awk -v limit=N -f scripts/answer_diff.awk PINNED PRINTED
# compares line by line (trailing blank lines ignored), prints at most N differing lines
# (numbered, the pinned one first; N = 0 prints nothing) and exits 1 if any line differs.
FNR == NR { want[FNR] = $0; nw = FNR; next }
{ got[FNR] = $0; ng = FNR }
END {
  while (nw > 0 && want[nw] ~ /^[ \t]*$/) nw--
  while (ng > 0 && got[ng] ~ /^[ \t]*$/) ng--
  n = (nw > ng) ? nw : ng
  bad = 0
  for (i = 1; i <= n; i++) {
    w = (i <= nw) ? want[i] : "(no line)"
    g = (i <= ng) ? got[i] : "(no line)"
    if (w != g) {
      bad++
      if (bad <= limit) {
        printf "  line %3d pinned : %s\n", i, w
        printf "  line %3d printed: %s\n", i, g
      }
    }
  }
  if (bad > limit && limit > 0) printf "  … and %d more differing lines\n", bad - limit
  exit bad > 0
}
