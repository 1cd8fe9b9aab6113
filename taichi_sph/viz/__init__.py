"""Pictures and files for people, from the run directory alone (no Taichi): velocity frames
and GIFs, the paper's figures, ParaView files and the HTML report."""
