"""usar's BRW (Alg 4) and ANT (Alg 2, 8-neighbourhood) models on Mesa 3, for the side-by-side
benchmark (benches/peers/README.md). Same command line and JSON as the Rust peers.

Mesa's idiom: robots are CellAgents on an OrthogonalMooreGrid of capacity 1; the model steps
them with AgentSet.do in two stages (decide on what every window shows at the start of the
step, then advance in id order, so a cell already taken this step went to a lower id); the
mother releases the next robot into the entrance after the moves. Terrain is a list indexed
by cell, as the Rust peers keep it.
"""

import argparse
import json
import math
import sys
import time

from mesa import Model
from mesa.discrete_space import CellAgent, OrthogonalMooreGrid

FREE, OBSTACLE, VICTIM = 0, 1, 2
# E, NE, N, NW, W, SW, S, SE: counter-clockwise from east, as usar's NEIGHBOURS_8.
DIRS = [(1, 0), (1, 1), (0, 1), (-1, 1), (-1, 0), (-1, -1), (0, -1), (1, -1)]
PATIENCE = 3
BLOCKED, OPEN = -2, -1  # window codes; an agent's id (>= 0) otherwise


def load_map(path):
    with open(path) as f:
        lines = [l.rstrip("\n") for l in f]
    height = int(lines[1].split()[1])
    width = int(lines[2].split()[1])
    rows = [l for l in lines[4:] if l.strip()]
    if len(rows) != height:
        raise ValueError(f"{path}: {len(rows)} rows for a height of {height}")
    cells = [OBSTACLE] * (width * height)
    for r, row in enumerate(rows):
        y = height - 1 - r
        for x, c in enumerate(row):
            cells[y * width + x] = FREE if c in ".GS" else VICTIM if c == "V" else OBSTACLE
    return width, height, cells


class Robot(CellAgent):
    """One robot: its release order `rid`, its strategy state, and the cell it aims at."""

    def __init__(self, model, cell, rid):
        super().__init__(model)
        self.rid = rid
        self.cell = cell
        self.intent = None
        if model.ant:
            self.visits = [0] * (model.width * model.height)
            self.blocked = self.backoff = self.heading = 0
        else:
            self.heading, self.remaining, self.spare = None, 0, None
        self.model.found |= self.arrive(cell)

    def arrive(self, cell):
        self.cell = cell
        x, y = cell.coordinate
        i = y * self.model.width + x
        if self.model.ant:
            self.visits[i] += 1
        return self.model.sees_victim[i]

    def window(self):
        m = self.model
        x, y = self.cell.coordinate
        win = []
        for dx, dy in DIRS:
            nx, ny = x + dx, y + dy
            if not (0 <= nx < m.width and 0 <= ny < m.height) or m.terrain[ny * m.width + nx] != FREE:
                win.append(BLOCKED)
            else:
                c = m.grid[(nx, ny)]
                win.append(OPEN if c.is_empty else c.agents[0].rid)
        return win

    def decide(self):
        win = self.window()
        k = self.ant(win) if self.model.ant else self.brownian(win)
        if k is None:
            self.intent = None
        else:
            x, y = self.cell.coordinate
            self.intent = self.model.grid[(x + DIRS[k][0], y + DIRS[k][1])]

    def advance(self):
        self.model.agent_steps += 1
        if self.intent is not None and self.intent.is_empty:
            self.model.found |= self.arrive(self.intent)

    # Alg 4, eq 3.1
    def normal(self):
        if self.spare is not None:
            z, self.spare = self.spare, None
            return z
        u1 = 1.0 - self.random.random()
        u2 = self.random.random()
        r = math.sqrt(-2.0 * math.log(u1))
        self.spare = r * math.sin(math.tau * u2)
        return r * math.cos(math.tau * u2)

    def brownian(self, win):
        if self.heading is not None and self.remaining > 0 and win[self.heading] == OPEN:
            self.remaining -= 1
            return self.heading
        cap = self.model.cap
        z = self.normal()
        omega = max(1, min(cap, int(min(abs(1.0 / z) if z != 0 else math.inf, cap) + 0.5)))
        options = [k for k in (0, 2, 4, 6) if win[k] == OPEN]
        if not options:
            self.heading, self.remaining = None, 0
            return None
        self.heading = options[self.random.randrange(len(options))]
        self.remaining = omega - 1
        return self.heading

    # Alg 2 with usar's traffic rules
    @staticmethod
    def corner_ok(win, k):
        return k % 2 == 0 or (win[(k + 7) % 8] != BLOCKED and win[(k + 1) % 8] != BLOCKED)

    def can_move(self, win, k):
        return win[k] == OPEN and self.corner_ok(win, k)

    def ant(self, win):
        m = self.model
        x, y = self.cell.coordinate
        best, ties, choice = None, 0, None
        for k in range(8):
            if win[k] == BLOCKED or not self.corner_ok(win, k):
                continue
            v = self.visits[(y + DIRS[k][1]) * m.width + x + DIRS[k][0]]
            if best is None or v < best:
                best, ties, choice = v, 1, k
            elif v == best:
                ties += 1
                if self.random.randrange(ties) == 0:
                    choice = k
        if choice is None:
            return None
        if self.backoff > 0:
            self.backoff -= 1
            if self.can_move(win, self.heading):
                return self.heading
            self.backoff = 0
        if self.can_move(win, choice):
            self.blocked = 0
            return choice
        other = win[choice]
        if other < 0:
            return None
        self.blocked += 1
        if not (other < self.rid or (self.blocked > PATIENCE and self.random.random() < 0.5)):
            return None
        self.blocked = 0
        options = [j for j in range(8) if self.can_move(win, j)]
        if not options:
            return None
        self.heading = options[self.random.randrange(len(options))]
        self.backoff = self.random.randint(0, PATIENCE)
        return self.heading


class Rescue(Model):
    """A team of robots released one at a time by the mother into the entrance."""

    def __init__(self, field, ant, agents, seed):
        super().__init__(seed=seed)
        self.width, self.height, self.terrain = field
        self.ant, self.team = ant, agents
        self.cap = max(self.width, self.height)
        w = self.width
        self.sees_victim = [
            any(
                0 <= i % w + dx < w and 0 <= i // w + dy < self.height and self.terrain[(i // w + dy) * w + i % w + dx] == VICTIM
                for dx, dy in DIRS
            )
            for i in range(w * self.height)
        ]
        free = [(i % w, i // w) for i in range(w * self.height) if self.terrain[i] == FREE]
        self.entrance = min(free, key=lambda p: (p[0] ** 2 + p[1] ** 2, p[1], p[0]))
        self.grid = OrthogonalMooreGrid((self.width, self.height), torus=False, capacity=1, random=self.random)
        self.found, self.agent_steps, self.released = False, 0, 0
        self.release()

    def release(self):
        cell = self.grid[self.entrance]
        if self.released < self.team and cell.is_empty:
            Robot(self, cell, self.released)
            self.released += 1

    def step(self):
        self.agents.do("decide")
        self.agents.do("advance")
        self.release()


def main():
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--map", required=True)
    p.add_argument("--model", choices=["brw", "ant"], default="brw")
    p.add_argument("--agents", type=int, default=10)
    p.add_argument("--runs", type=int, default=1)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--stop", choices=["first-victim", "max-steps"], default="first-victim")
    p.add_argument("--max-steps", type=int, default=1_000_000)
    a = p.parse_args()
    try:
        field = load_map(a.map)
    except (OSError, ValueError, IndexError) as e:
        sys.exit(f"mesa: {a.map}: {e}")
    runs = []
    for r in range(a.runs):
        model = Rescue(field, a.model == "ant", a.agents, a.seed + r)
        steps, discovery = 0, None
        t = time.perf_counter()
        while not (model.found and a.stop == "first-victim") and steps < a.max_steps:
            model.step()
            steps += 1
            if model.found and discovery is None:
                discovery = steps
        seconds = time.perf_counter() - t
        runs.append({"seed": a.seed + r, "steps": steps, "agent_steps": model.agent_steps, "discovery": discovery, "seconds": seconds})
    print(json.dumps({"implementation": "mesa", "model": a.model, "map": a.map, "agents": a.agents, "stop": a.stop, "runs": runs}))


if __name__ == "__main__":
    main()
