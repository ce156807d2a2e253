"""Reader of end-view photographs of a drum (PNG / JPEG, via matplotlib.image / Pillow): one image
or a glob of frames, as grey-level arrays in [0, 1] (row 0 at the top of the picture)."""

from __future__ import annotations

import glob as globmod
from dataclasses import dataclass
from pathlib import Path

import numpy as np


@dataclass(frozen=True)
class ImageSeries:
    """Grey images (T, H, W) in [0, 1], their paths and the source kind."""

    images: np.ndarray
    paths: tuple[str, ...]
    source_kind: str = "image"


def to_grey(img: np.ndarray) -> np.ndarray:
    """Luma (Rec. 601) of an RGB(A) or grey image, scaled to [0, 1]."""
    a = np.asarray(img, dtype=np.float64)
    if a.max() > 1.0:
        a = a / 255.0
    if a.ndim == 3:
        a = 0.299 * a[..., 0] + 0.587 * a[..., 1] + 0.114 * a[..., 2]
    return a


def read_images(pattern) -> ImageSeries:
    """Read one image or a glob of images (same size) as an :class:`ImageSeries`."""
    import matplotlib.image as mpimg

    paths = sorted(globmod.glob(str(pattern))) if any(c in str(pattern) for c in "*?[") else [str(pattern)]
    if not paths:
        raise ValueError(f"no images match {str(pattern)!r}")
    imgs = []
    for p in paths:
        if not Path(p).is_file():
            raise ValueError(f"image {p!r} not found")
        imgs.append(to_grey(mpimg.imread(p)))
    shapes = {i.shape for i in imgs}
    if len(shapes) > 1:
        raise ValueError(f"images {str(pattern)!r} differ in size {sorted(shapes)}: a series needs one size")
    return ImageSeries(np.stack(imgs), tuple(paths))
