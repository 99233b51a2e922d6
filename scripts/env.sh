# Sourced by the scripts: a private XDG_RUNTIME_DIR when none is set (Mesa's WSI and the
# validation layer want one; CI machines and containers often have none).
if [ -z "${XDG_RUNTIME_DIR:-}" ] || [ ! -d "${XDG_RUNTIME_DIR}" ]; then
    XDG_RUNTIME_DIR="$(mktemp -d -t blinn-xdg.XXXXXX)"
    export XDG_RUNTIME_DIR
fi
