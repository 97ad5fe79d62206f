"""Helpers shared by the Python tools that drive gmix (gmix study, gmix calibrate): where the
gmix program is. Installed in share/gmix/common; the tools find it at ../common from their own
folder, in the source tree and installed alike."""
import os
import shutil


def gmix_exe(here, command):
    """The gmix program: $GMIX_EXE, else the build or install tree next to the calling tool
    (here: its folder), else gmix on the PATH. None when there is none; the caller reports
    'set GMIX_EXE or run gmix <command>'."""
    exe = os.environ.get("GMIX_EXE")
    if exe and os.path.exists(exe):
        return os.path.abspath(exe)
    for c in (os.path.join(here, "../../build/bin/gmix"), os.path.join(here, "../../bin/gmix"),
              os.path.join(here, "../../../bin/gmix")):
        if os.path.exists(c):
            return os.path.abspath(c)
    return shutil.which("gmix")


def missing_gmix(command):
    return f"cannot find the gmix program (set GMIX_EXE or run 'gmix {command}')"
