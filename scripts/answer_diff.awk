# The answer check's comparison, shared by scripts/answer.sh and scripts/stub_proof.sh:
#   awk -v limit=N [-v show=1] -f scripts/answer_diff.awk PINNED PRINTED
# compares line by line (trailing blank lines ignored), prints at most N differing lines
# (N = 0 prints nothing) and exits 1 if any line differs. Each differing line is shown as it was
# printed, with where it first differs from the pinned one (after which words, as task.sh check
# names the quantity), so that a student hears what is wrong before reading the answer; with
# show=1 (answer.sh --show) the pinned line is printed above it instead.

# The numbers of s in tokens[1..n] and where each starts in starts[1..n]; returns n.
function numbers(s, tokens, starts,    n, at, rest) {
  n = 0; at = 0; rest = s
  while (match(rest, /-?[0-9]+(\.[0-9]+)?(e[-+]?[0-9]+)?/)) {
    n++
    tokens[n] = substr(rest, RSTART, RLENGTH)
    starts[n] = at + RSTART
    at += RSTART + RLENGTH - 1
    rest = substr(rest, RSTART + RLENGTH)
  }
  return n
}

# Where the printed line g first differs from the pinned line w, in words.
function where(w, g,    nw, ng, tw, sw, tg, sg, i, words) {
  if (w == "(no line)") return "a line the pinned answer does not have"
  if (g == "(no line)") return "missing: the pinned answer has a line here"
  nw = numbers(w, tw, sw); ng = numbers(g, tg, sg)
  for (i = 1; i <= nw && i <= ng; i++) {
    if (tw[i] != tg[i]) {
      words = substr(w, 1, sw[i] - 1)
      gsub(/[ \t]+/, " ", words); sub(/^ /, "", words); sub(/ $/, "", words)
      if (length(words) > 50) words = "…" substr(words, length(words) - 49)
      return (words == "") ? "at its first number" : "at the number after \"" words "\""
    }
  }
  if (nw != ng) return "it has " ng " numbers where the pinned line has " nw
  return "in its words"
}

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
        if (show) {
          printf "  line %3d pinned : %s\n", i, w
          printf "  line %3d printed: %s\n", i, g
        } else {
          printf "  line %3d printed: %s\n", i, g
          printf "           differs: %s\n", where(w, g)
        }
      }
    }
  }
  if (bad > limit && limit > 0) printf "  … and %d more differing lines\n", bad - limit
  exit bad > 0
}
