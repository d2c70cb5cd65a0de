#pragma once
// How many threads a parallel stage uses: `requested` when positive, else all hardware threads.
namespace kitchenmap {
int threadCount(int requested);
}
