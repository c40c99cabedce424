#!/usr/bin/env bash
# Re-fetches the vendored uPlot (crates/bbsim-output/assets/uplot/) from the npm registry at the
# pinned version, checks the tarball against the pinned sha512 integrity, and copies the three files
# report.html embeds (the minified IIFE build, its CSS, the licence). Needs npm and the registry;
# building bbsim does not (the files are committed and embedded with include_str!).
#
#   tools/vendor_uplot.sh            # the pinned version: the files must come out unchanged
#   tools/vendor_uplot.sh --check    # the same, and fail if the committed files differ
#
# To move to another version: change VERSION and INTEGRITY (`npm view uplot@X dist.integrity`),
# run this, update assets/uplot/README.md (version, hashes) and check the report in a browser.
set -euo pipefail
VERSION=1.6.32
INTEGRITY='sha512-KIMVnG68zvu5XXUbC4LQEPnhwOxBuLyW1AHtpm6IKTXImkbLgkMy+jabjLgSLMasNuGGzQm/ep3tOkyTxpiQIw=='
cd "$(dirname "$0")/.."
DEST=crates/bbsim-output/assets/uplot
TMP="$(mktemp -d)"
trap 'rm -rf "$TMP"' EXIT
(cd "$TMP" && npm pack --silent "uplot@$VERSION" >/dev/null)
TGZ="$TMP/uplot-$VERSION.tgz"
GOT="sha512-$(openssl dgst -sha512 -binary "$TGZ" | base64 -w0)"
if [ "$GOT" != "$INTEGRITY" ]; then
    echo "vendor_uplot: uplot-$VERSION.tgz has integrity $GOT, expected $INTEGRITY" >&2
    exit 1
fi
tar -xzf "$TGZ" -C "$TMP"
if [ "${1:-}" = "--check" ]; then
    for f in dist/uPlot.iife.min.js dist/uPlot.min.css LICENSE; do
        cmp "$TMP/package/$f" "$DEST/$(basename "$f")" || { echo "vendor_uplot: $DEST/$(basename "$f") differs from uplot-$VERSION's $f" >&2; exit 1; }
    done
    echo "vendor_uplot: $DEST is uplot $VERSION as published"
    exit 0
fi
cp "$TMP/package/dist/uPlot.iife.min.js" "$TMP/package/dist/uPlot.min.css" "$TMP/package/LICENSE" "$DEST/"
(cd "$DEST" && sha256sum uPlot.iife.min.js uPlot.min.css LICENSE)
echo "vendor_uplot: copied uplot $VERSION (integrity checked) into $DEST"
