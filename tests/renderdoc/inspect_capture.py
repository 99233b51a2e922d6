#!/usr/bin/python3
"""Opens a RenderDoc capture with RenderDoc's own replay (Debian's python3-renderdoc) and
prints, as JSON, every debug-label marker with the draws inside it. With an EXR path, also
saves the colour target bound at the last draw of the marker named `target` there.

Usage: inspect_capture.py CAPTURE.rdc [OUT.exr TARGET_MARKER]
Exit 1 with a message on stderr when the capture cannot be opened or replayed.
"""
import json
import sys

import renderdoc as rd


def fail(message):
    print(message, file=sys.stderr)
    sys.exit(1)


def draws_under(action):
    """The draw actions inside `action`, depth first."""
    found = []
    for child in action.children:
        if child.flags & rd.ActionFlags.Drawcall:
            found.append(child)
        found.extend(draws_under(child))
    return found


def markers(actions, sfile, out):
    for action in actions:
        if action.flags & rd.ActionFlags.PushMarker:
            out.append((action.GetName(sfile), action))
        markers(action.children, sfile, out)
    return out


def output_target(controller):
    targets = [t for t in controller.GetPipelineState().GetOutputTargets()]
    for t in targets:
        # RenderDoc 1.24 names it resourceId; later versions call it resource.
        rid = getattr(t, "resourceId", None) or getattr(t, "resource", None)
        if rid is not None and rid != rd.ResourceId.Null():
            return rid
    return None


def main():
    if len(sys.argv) not in (2, 4):
        fail(__doc__)
    rd.InitialiseReplay(rd.GlobalEnvironment(), [])
    capture = rd.OpenCaptureFile()
    if capture.OpenFile(sys.argv[1], "", None) != rd.ResultCode.Succeeded:
        fail(f"{sys.argv[1]}: RenderDoc cannot open it")
    if not capture.LocalReplaySupport():
        fail(f"{sys.argv[1]}: this machine cannot replay it")
    result, controller = capture.OpenCapture(rd.ReplayOptions(), None)
    if result != rd.ResultCode.Succeeded:
        fail(f"{sys.argv[1]}: replay failed: {result}")
    sfile = controller.GetStructuredFile()
    found = markers(controller.GetRootActions(), sfile, [])
    report = {"markers": [{"name": name, "draws": len(draws_under(a))} for name, a in found]}
    if len(sys.argv) == 4:
        wanted = [a for name, a in found if name == sys.argv[3]]
        if not wanted or not draws_under(wanted[-1]):
            fail(f"no marker '{sys.argv[3]}' with draws")
        last = draws_under(wanted[-1])[-1]
        controller.SetFrameEvent(last.eventId, True)
        rid = output_target(controller)
        if rid is None:
            fail("the last draw has no colour target")
        save = rd.TextureSave()
        save.resourceId = rid
        save.destType = rd.FileType.EXR
        save.mip = 0
        save.alpha = rd.AlphaMapping.Preserve
        if not controller.SaveTexture(save, sys.argv[2]):
            fail(f"saving the target to {sys.argv[2]} failed")
        report["saved"] = sys.argv[2]
    print(json.dumps(report))
    controller.Shutdown()
    capture.Shutdown()
    rd.ShutdownReplay()


if __name__ == "__main__":
    main()
