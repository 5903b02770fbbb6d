"""Twin critics Q_k(o, a)_i for every agent i: the MAAC-style attention critic and the twin-Q MLP baseline.

Both take observations (B, N, obs_dim) and actions (B, N, act_dim) and return Q of shape (2, B, N):
one value per twin k and agent i (with ``value_bins``, its histogram's logits, (2, B, N, bins); with ``members``,
an ensemble's K critics in place of the twin, (K, B, N)). Both twins live
in one module with stacked weights, so one batched matmul (``torch.baddbmm``) evaluates both. Weights are shared
across agents (agent-symmetric), and agents sit in the batch dimension, never in a Python loop. Both critics see
the same information: agent i's own observation and action and all other agents' observations and actions.

A new critic is a class with that ``forward(obs, act, need_weights=False) -> (q, weights or None)``, built as
``Class(n_agents, obs_dim, act_dim, hidden_sizes[, heads], layer_norm=False)``; register it in
``replication/variants.py``.
"""

from __future__ import annotations

import math

import torch
from torch import nn
from torch.nn import functional as F

from replication.errors import ConfigError
from replication.variants import VARIANTS

N_TWINS = 2


class TwinLinear(nn.Module):
    """K independent linear layers applied as one batched matmul: (K, rows, in) -> (K, rows, out)."""

    def __init__(self, in_features: int, out_features: int, n: int = N_TWINS):
        super().__init__()
        bound = 1.0 / math.sqrt(in_features)  # nn.Linear's default init, per twin
        self.weight = nn.Parameter(torch.empty(n, in_features, out_features).uniform_(-bound, bound))
        self.bias = nn.Parameter(torch.empty(n, 1, out_features).uniform_(-bound, bound))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.baddbmm(self.bias, x, self.weight)


class TwinLayerNorm(nn.Module):
    """LayerNorm over the features of each twin, with each twin's own gain and bias: (K, rows, f) -> same."""

    def __init__(self, features: int, n: int = N_TWINS):
        super().__init__()
        self.features = (features,)
        self.weight = nn.Parameter(torch.ones(n, 1, features))
        self.bias = nn.Parameter(torch.zeros(n, 1, features))

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        return torch.addcmul(self.bias, F.layer_norm(x, self.features), self.weight)


def _norms(sizes: list[int], layer_norm: bool, members: int = N_TWINS) -> nn.ModuleList | None:
    """One TwinLayerNorm per hidden layer (``sac.critic_layer_norm``, a departure), or None: the paper's plain MLPs."""
    return nn.ModuleList(TwinLayerNorm(f, members) for f in sizes) if layer_norm else None


def _activated(x: torch.Tensor, norm: nn.Module | None, dropout: float, training: bool) -> torch.Tensor:
    """A hidden layer's output as DroQ orders it: dropout (``sac.critic_dropout``), LayerNorm, ReLU; the paper's
    plain MLP has only the ReLU."""
    if dropout:
        x = F.dropout(x, dropout, training)
    return F.relu(x if norm is None else norm(x), inplace=True)


def cyclic_order(n_agents: int) -> torch.Tensor:
    """(N, N) index: row i lists agents i, i+1, ..., i+N-1 (mod N); agent i's view of the team."""
    return (torch.arange(n_agents)[:, None] + torch.arange(n_agents)[None, :]) % n_agents


class BaselineCritic(nn.Module):
    """Classical double Q-network: twin MLPs on [o_i, a_i, o_j, a_j for j = i+1, ... (cyclic)].

    With ``factored`` (``sac.critic_input: factored``, a departure) the input is split as MAAC's critic splits it:
    agent i's own (o_i, a_i) through a local layer, the other agents' through an interaction layer of the same
    width (the MLP that stands where the attention critic has its weighted sum), the two merged by the second layer.
    ``members`` MLPs in place of the twin (``sac.critic_ensemble``), ``dropout`` on their hidden layers
    (``sac.critic_dropout``): departures of the critic bench, as for the attention critic.
    """

    def __init__(
        self,
        n_agents: int,
        obs_dim: int,
        act_dim: int,
        hidden_sizes: list[int],
        layer_norm: bool = False,
        factored: bool = False,
        value_bins: int = 0,
        members: int = N_TWINS,
        dropout: float = 0.0,
    ):
        super().__init__()
        self.register_buffer("order", cyclic_order(n_agents), persistent=False)
        self.factored, self.members, self.dropout = factored, members, dropout
        own = obs_dim + act_dim
        if factored:
            if len(hidden_sizes) != 2:
                raise ConfigError(f"sac.hidden_sizes: got {hidden_sizes}, the factored baseline expects two sizes")
            embed, merged = hidden_sizes
            self.local = TwinLinear(own, embed, members)
            self.interaction = TwinLinear((n_agents - 1) * own, embed, members) if n_agents > 1 else None
            self.hidden = nn.ModuleList([TwinLinear(2 * embed, merged, members)])
        else:
            sizes = [n_agents * own, *hidden_sizes]
            pairs = zip(sizes[:-1], sizes[1:], strict=True)
            self.hidden = nn.ModuleList(TwinLinear(a, b, members) for a, b in pairs)
        self.out = TwinLinear(hidden_sizes[-1], max(1, value_bins), members)
        self.value_shape = (value_bins,) if value_bins else ()
        self.norms = _norms(list(hidden_sizes), layer_norm, members)

    def forward(self, obs: torch.Tensor, act: torch.Tensor, need_weights: bool = False) -> tuple[torch.Tensor, None]:
        batch, n = obs.shape[:2]
        x = torch.cat((obs, act), dim=-1)[:, self.order].reshape(1, batch * n, -1).expand(self.members, -1, -1)
        if self.factored:
            x = self._factored_input(x)
        for k, layer in enumerate(self.hidden, start=int(self.factored)):
            x = _activated(layer(x), None if self.norms is None else self.norms[k], self.dropout, self.training)
        return self.out(x).view(self.members, batch, n, *self.value_shape), None

    def _factored_input(self, x: torch.Tensor) -> torch.Tensor:
        """[relu(local(o_i, a_i)), relu(interaction(the others' rows))]: (members, B*N, 2 * embed)."""
        own = self.local.weight.shape[1]
        parts = [self.local(x[..., :own])]
        if self.interaction is not None:
            parts.append(self.interaction(x[..., own:]))
        else:  # a lone agent: nothing to interact with
            parts.append(torch.zeros_like(parts[0]))
        if self.dropout:
            parts = [F.dropout(p, self.dropout, self.training) for p in parts]
        if self.norms is not None:
            parts = [self.norms[0](p) for p in parts]
        return F.relu(torch.cat(parts, dim=-1), inplace=True)


class OwnRowCritic(nn.Module):
    """Twin MLPs on agent i's own (o_i, a_i) only, shared across agents: (2, B, N). Not a variant: the per-agent
    event critic (``sac.*_critic: own``), the same whichever critic the variant has."""

    def __init__(self, n_agents: int, obs_dim: int, act_dim: int, hidden_sizes: list[int], layer_norm: bool = False):
        super().__init__()
        sizes = [obs_dim + act_dim, *hidden_sizes]
        self.hidden = nn.ModuleList(TwinLinear(a, b) for a, b in zip(sizes[:-1], sizes[1:], strict=True))
        self.out = TwinLinear(sizes[-1], 1)
        self.norms = _norms(list(hidden_sizes), layer_norm)

    def forward(self, obs: torch.Tensor, act: torch.Tensor, need_weights: bool = False) -> tuple[torch.Tensor, None]:
        batch, n = obs.shape[:2]
        x = torch.cat((obs, act), dim=-1).reshape(1, batch * n, -1).expand(N_TWINS, -1, -1)
        for k, layer in enumerate(self.hidden):
            x = F.relu(layer(x) if self.norms is None else self.norms[k](layer(x)))
        return self.out(x).view(N_TWINS, batch, n), None


class AttentionCritic(nn.Module):
    """MAAC-style twin critic with multi-head attention over the other agents (§2.3, §3.3).

    e_j = relu(W_e [o_j, a_j]); per head h: q_i = W_q e_i, k_j = W_k e_j, v_j = relu(W_v e_j);
    x_i = concat_h sum_{j != i} softmax_j(q_i . k_j / sqrt(d_h)) v_j; Q_i = W_2 relu(W_1 [e_i, x_i]).
    With ``need_weights`` it also returns the attention weights (2, B, heads, N, N), zero on the diagonal.
    ``members`` and ``dropout``: as for the baseline (the ensemble in place of the twin; dropout after the encoder
    and the merge layer, where LayerNorm goes).
    """

    def __init__(
        self,
        n_agents: int,
        obs_dim: int,
        act_dim: int,
        hidden_sizes: list[int],
        heads: int,
        layer_norm: bool = False,
        value_bins: int = 0,
        members: int = N_TWINS,
        dropout: float = 0.0,
    ):
        super().__init__()
        if len(hidden_sizes) != 2:
            raise ConfigError(f"sac.hidden_sizes: got {hidden_sizes}, the attention critic expects two sizes")
        embed, merged = hidden_sizes
        if embed % heads:
            raise ConfigError(f"sac.hidden_sizes[0]: got {embed}, expected a multiple of sac.attention_heads={heads}")
        self.heads, self.head_dim = heads, embed // heads
        self.members, self.dropout = members, dropout
        self.encoder = TwinLinear(obs_dim + act_dim, embed, members)
        self.query, self.key, self.value = (TwinLinear(embed, embed, members) for _ in range(3))
        # The merge layer W_1 [e_i, x_i] is kept as two matmuls, W_1e e_i + W_1x x_i: no concatenation.
        self.merge_own = TwinLinear(embed, merged, members)
        bound = 1.0 / math.sqrt(2 * embed)
        self.merge_attended = nn.Parameter(torch.empty(members, embed, merged).uniform_(-bound, bound))
        self.out = TwinLinear(merged, max(1, value_bins), members)
        self.value_shape = (value_bins,) if value_bins else ()
        self.register_buffer("self_mask", torch.eye(n_agents, dtype=torch.bool), persistent=False)
        self.norms = _norms([embed, merged], layer_norm, members)  # after the encoder and after the merge layer

    def forward(
        self, obs: torch.Tensor, act: torch.Tensor, need_weights: bool = False
    ) -> tuple[torch.Tensor, torch.Tensor | None]:
        batch, n = obs.shape[:2]
        members = self.members
        joint = torch.cat((obs, act), dim=-1).reshape(1, batch * n, -1).expand(members, -1, -1)
        norms = (None, None) if self.norms is None else self.norms
        e = _activated(self.encoder(joint), norms[0], self.dropout, self.training)  # (2, B*N, E)
        # Twins and batch share one leading dimension, heads a strided view: (2B, heads, N, d_h). In this
        # 4-d, strided form SDPA takes its fused CPU kernel, with no copies in or out.
        split = (members * batch, n, self.heads, self.head_dim)
        query, key, value = self.query(e), self.key(e), F.relu(self.value(e), inplace=True)
        q, k, v = (t.view(split).transpose(1, 2) for t in (query, key, value))
        if n > 1:
            attended = F.scaled_dot_product_attention(q, k, v, attn_mask=~self.self_mask[:n, :n])
        else:  # a lone agent has no one to attend to
            attended = torch.zeros_like(q)
        attended = attended.transpose(1, 2).reshape(members, batch * n, -1)  # heads concatenated
        x = torch.baddbmm(self.merge_own(e), attended, self.merge_attended)
        x = _activated(x, norms[1], self.dropout, self.training)
        weights = self._weights(q, k).view(members, batch, self.heads, n, n) if need_weights else None
        return self.out(x).view(members, batch, n, *self.value_shape), weights

    @torch.no_grad()
    def _weights(self, q: torch.Tensor, k: torch.Tensor) -> torch.Tensor:
        """The attention map softmax_j(q_i . k_j / sqrt(d_h)), j != i: (..., heads, N, N)."""
        n = q.shape[-2]
        if n == 1:
            return torch.zeros(q.shape[:-1] + (1,))
        scores = (q @ k.transpose(-1, -2)) * (1.0 / math.sqrt(self.head_dim))
        return torch.softmax(scores.masked_fill(self.self_mask[:n, :n], float("-inf")), dim=-1)


def make_critic(
    variant: str,
    n_agents: int,
    obs_dim: int,
    act_dim: int,
    hidden_sizes: list[int],
    heads: int,
    layer_norm: bool = False,
    factored: bool = False,
    value_bins: int = 0,
    members: int = N_TWINS,
    dropout: float = 0.0,
):
    """The critic of a variant name, as ``replication.variants.VARIANTS`` registers it; ``factored`` asks for its
    own (o_i, a_i) apart from the others' (a critic factored by construction, the attention critic, is built as is);
    ``value_bins`` > 0 makes each Q a histogram: logits (2, B, N, bins) in place of values (2, B, N); ``members``
    critics in place of the twin, ``dropout`` on their hidden layers."""
    if variant not in VARIANTS:
        raise ConfigError(f"variant: got {variant!r}, expected one of {', '.join(VARIANTS)}")
    spec = VARIANTS[variant]
    extra = (heads,) if spec.takes_heads else ()
    options = {"factored": True} if factored and not spec.factored else {}
    options |= {"value_bins": value_bins} if value_bins else {}
    options |= {"members": members} if members != N_TWINS else {}
    options |= {"dropout": dropout} if dropout else {}
    return spec.critic_class()(n_agents, obs_dim, act_dim, hidden_sizes, *extra, layer_norm=layer_norm, **options)


def attention_entropy(weights: torch.Tensor) -> torch.Tensor:
    """Mean entropy (nats) of each query's attention distribution over the other agents."""
    return -(weights * torch.log(weights.clamp_min(1e-12))).sum(-1).mean()
