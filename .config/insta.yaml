# insta's settings for this workbook (insta reads .config/insta.yaml at the workspace root).
# A plain `cargo test` is the answer key: a differing answer is shown as a diff and fails, and
# nothing is written beside the pinned one (no .snap.new, no "run `cargo insta review`" footer,
# which would invite a student to overwrite the key). The instructor's regenerate flow sets its
# own mode: `cargo insta test` writes pending snapshots to review or reject, and
# scripts/regenerate.sh runs with INSTA_UPDATE=always (an environment variable wins over this file).
behavior:
  update: "no"
