"""A skill's policy weights, checked without torch and turned into torch tensors only when used.

Why: planning loads every skill (hashes, tensor names and shapes) but never runs a policy, and importing
torch costs more than a whole plan. :class:`TensorWeights` is the state dict as saved -- a read-only
mapping from tensor name to ``torch.Tensor`` -- whose file is parsed and validated at once by
safetensors' own reader, and whose tensors are made (torch imported) on first access, e.g. by
``nn.Module.load_state_dict``.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    import torch


class TensorWeights(Mapping[str, "torch.Tensor"]):
    """Tensor name → ``torch.Tensor`` of a safetensors file; ``shapes`` and ``dtypes`` need no torch."""

    def __init__(self, data: bytes) -> None:
        """Parse and validate ``data``; raises ``ValueError`` with safetensors' reason if it is unreadable."""
        from safetensors import SafetensorError, deserialize

        try:
            views = deserialize(data)
        except SafetensorError as err:
            raise ValueError(str(err)) from None
        self.shapes: dict[str, tuple[int, ...]] = {name: tuple(v["shape"]) for name, v in views}
        self.dtypes: dict[str, str] = {name: v["dtype"] for name, v in views}
        self._data = data
        self._tensors: dict[str, torch.Tensor] | None = None

    def _as_tensors(self) -> dict[str, torch.Tensor]:
        if self._tensors is None:
            from safetensors.torch import load

            self._tensors = load(self._data)
        return self._tensors

    def __getitem__(self, name: str) -> torch.Tensor:
        if name not in self.shapes:
            raise KeyError(name)
        return self._as_tensors()[name]

    def __iter__(self) -> Iterator[str]:
        return iter(self.shapes)

    def __len__(self) -> int:
        return len(self.shapes)

    def __repr__(self) -> str:
        return f"TensorWeights({ {k: list(v) for k, v in self.shapes.items()} })"
