"""A reading said again in the words the model learnt from.

The model draws from the words as written ("pitch a fastball with your right hand 5 times"). Where
they are words its captions never used, its draws may not show the action the understanding read
(a throw), though the reading itself is sure. ``plain_text`` says the same reading as a training
caption does: the kind's first training template for its side and direction, with the count, the
tempo and the size in the captions' own words ("throw the ball with your right hand five times").
Generation draws from it only where every draw for the words as written fails them.
"""

from __future__ import annotations

from ..kinds import KINDS


def plain_text(reading) -> str | None:
    """The words of a training caption for what ``reading`` asks (its kind, side, count, tempo,
    size and direction), or None for a reading of no kind or of several tracks."""
    from .. import synth

    if reading.kind not in KINDS or reading.tracks:
        return None
    k = KINDS[reading.kind]
    # a one-arm action done with both arms is drawn for the right arm and mirrored (``modifiers``)
    side = "right" if k.mirrored(reading.side) else reading.side
    side = (side if side in k.sides else None) or k.unnamed_side
    way = "backward" if reading.direction == "backward" and not reading.played_back else None
    kind = synth.KINDS[reading.kind]
    templates = synth.templates(kind, way)
    pool = synth.template_pool(kind, "train", side, way)
    # a side the reading names is said, and none is made up where it names none
    said_so = [i for i in pool if synth.names_side(templates[i]) == (side is not None)]
    if not said_so:
        return None
    text = templates[said_so[0]].format(**synth.side_phrases(side))
    said = [text.rstrip("?")]
    if reading.count in synth.COUNT_WORDS and k.counted:
        said.append(synth.COUNT_WORDS[reading.count][0])
    if reading.tempo in synth.SPEED_WORDS:
        said.append(synth.SPEED_WORDS[reading.tempo][0])
    if reading.size in k.sizes:
        said.append(k.sizes[reading.size][0])
    return " ".join(said)
