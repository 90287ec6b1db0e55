// The live viewer on SDL2: the frame rendered on the CPU, shown 1:1 in a window.
// Input becomes the same KeyFrames a --keys script holds (scene/controls.hpp), one
// per rendered frame, so what the window shows after a run of key presses is the
// image `render --keys` makes of the same presses:
//   - every key press (not auto-repeat) is queued and becomes one frame of its own;
//   - once the queue is empty, the movement and arrow keys held for kHoldDelayMs or
//     more make a frame together, each frame, for as long as they are held.
// A frame is rendered only when the controls change; the title shows the view, the
// tessellation factor, the camera, the number of key frames applied and the last
// frame's render time.
#include "app/viewer.hpp"

#include <array>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <vector>

#include <SDL.h>

#include "scene/errors.hpp"
#include "scene/image_io.hpp"

namespace ts::app {

namespace {

// The seed's keys on a keyboard; the number row stands in for the numpad too.
bool keyOf(SDL_Scancode code, Key& key) {
    switch (code) {
    case SDL_SCANCODE_W: key = Key::W; return true;
    case SDL_SCANCODE_A: key = Key::A; return true;
    case SDL_SCANCODE_S: key = Key::S; return true;
    case SDL_SCANCODE_D: key = Key::D; return true;
    case SDL_SCANCODE_E: key = Key::E; return true;
    case SDL_SCANCODE_Q: key = Key::Q; return true;
    case SDL_SCANCODE_LEFT: key = Key::Left; return true;
    case SDL_SCANCODE_RIGHT: key = Key::Right; return true;
    case SDL_SCANCODE_UP: key = Key::Up; return true;
    case SDL_SCANCODE_DOWN: key = Key::Down; return true;
    case SDL_SCANCODE_KP_0: case SDL_SCANCODE_0: key = Key::Num0; return true;
    case SDL_SCANCODE_KP_1: case SDL_SCANCODE_1: key = Key::Num1; return true;
    case SDL_SCANCODE_KP_2: case SDL_SCANCODE_2: key = Key::Num2; return true;
    case SDL_SCANCODE_KP_3: case SDL_SCANCODE_3: key = Key::Num3; return true;
    case SDL_SCANCODE_KP_4: case SDL_SCANCODE_4: key = Key::Num4; return true;
    case SDL_SCANCODE_KP_5: case SDL_SCANCODE_5: key = Key::Num5; return true;
    case SDL_SCANCODE_KP_6: case SDL_SCANCODE_6: key = Key::Num6; return true;
    default: return false;
    }
}

bool isMovement(Key k) { return int(k) <= int(Key::Down); }

// A movement key acts as held only once it has been down this long, as a keyboard's
// auto-repeat waits before it repeats: a tap is one key frame even when its release
// arrives a frame late. Without the wait, a loaded machine's xdotool tap (press,
// 12 ms, release) once moved the viewer's camera twice.
constexpr Uint32 kHoldDelayMs = 300;

// The movement keys pressed and not released, and since when (SDL ticks).
struct HeldKeys {
    KeyFrame down;
    std::array<Uint32, 32> since{};

    void press(Key k, Uint32 at) {
        if (!down.has(k)) since[size_t(k)] = at;
        down.add(k);
    }
    void release(Key k) { down.keys &= ~KeyFrame{}.add(k).keys; }
    // The keys held for kHoldDelayMs or more at `now`, and in `wait` the ticks until
    // the next of the others will be (0 when there is none).
    KeyFrame acting(Uint32 now, Uint32& wait) const {
        KeyFrame f;
        wait = 0;
        for (uint32_t rest = down.keys; rest != 0; rest &= rest - 1) {
            const int k = __builtin_ctz(rest);
            const Uint32 heldFor = now - since[size_t(k)];
            if (heldFor >= kHoldDelayMs)
                f.keys |= 1u << k;
            else if (wait == 0 || kHoldDelayMs - heldFor < wait)
                wait = kHoldDelayMs - heldFor;
        }
        return f;
    }
};

const char* viewTitle(FrameView v) {
    switch (v) {
    case FrameView::Final: return "final scene";
    case FrameView::Lighting: return "lighting stages";
    case FrameView::Tessellation: return "tessellation stages";
    case FrameView::Bonus: return "bonus scene";
    }
    return "?";
}

// Owns the SDL objects; releases them in reverse order on every path out.
struct Window {
    SDL_Window* window = nullptr;
    SDL_Renderer* renderer = nullptr;
    SDL_Texture* texture = nullptr;
    ~Window() {
        if (texture) SDL_DestroyTexture(texture);
        if (renderer) SDL_DestroyRenderer(renderer);
        if (window) SDL_DestroyWindow(window);
        SDL_Quit();
    }
};

}  // namespace

int runViewer(const FrameJob& request, std::ostream& out, std::ostream& err) {
    if (!request.cameraPath.empty()) throw InputError("view: --camera-path is for render --frames");
    if (request.scene == SceneKind::Sphere) throw InputError("view: --scene sphere has a fixed camera");
    FrameJob job = request;
    job.live = true;
    SceneRenderer scene(job);
    Pipeline pipeline;
    const int w = job.settings.width, h = job.settings.height;

    // Without a display SDL falls back to drivers that show nothing (offscreen, KMS):
    // refuse rather than render to nowhere. SDL_VIDEODRIVER set means the user chose.
    if (!std::getenv("DISPLAY") && !std::getenv("WAYLAND_DISPLAY") && !std::getenv("SDL_VIDEODRIVER"))
        throw InputError("view: no display (DISPLAY and WAYLAND_DISPLAY are not set)");
    if (SDL_Init(SDL_INIT_VIDEO) != 0) throw InputError(std::string("view: cannot open a display: ") + SDL_GetError());
    Window win;
    win.window = SDL_CreateWindow("tileshade", SDL_WINDOWPOS_CENTERED, SDL_WINDOWPOS_CENTERED, w, h, 0);
    if (!win.window) throw InputError(std::string("view: cannot create a window: ") + SDL_GetError());
    // The software renderer copies our bytes 1:1: no GPU needed, none assumed.
    win.renderer = SDL_CreateRenderer(win.window, -1, SDL_RENDERER_SOFTWARE);
    if (win.renderer) win.texture = SDL_CreateTexture(win.renderer, SDL_PIXELFORMAT_RGBA32, SDL_TEXTUREACCESS_STREAMING, w, h);
    if (!win.texture) throw InputError(std::string("view: cannot create a renderer: ") + SDL_GetError());

    ControlState state = scene.finalControls();  // --keys replayed first
    long long keyFrames = (long long)job.keys.size();
    std::deque<KeyFrame> pressed;
    HeldKeys held;
    std::vector<uint8_t> bytes(size_t(w) * size_t(h) * 4);
    bool dirty = true, running = true;
    double lastMs = 0.0;
    out << "tileshade view: Esc or closing the window quits\n" << std::flush;

    while (running) {
        SDL_Event e;
        // Wait while nothing changes; poll while keys are queued or act as held; while
        // a key is held for less than kHoldDelayMs, wait until it will have been.
        Uint32 holdWait = 0;
        const bool busy = dirty || !pressed.empty() || held.acting(SDL_GetTicks(), holdWait).keys != 0;
        const int got = busy            ? SDL_PollEvent(&e)
                        : holdWait != 0 ? SDL_WaitEventTimeout(&e, int(holdWait))
                                        : SDL_WaitEvent(&e);
        if (got) {
            do {
                if (e.type == SDL_QUIT) running = false;
                if (e.type == SDL_WINDOWEVENT && e.window.event == SDL_WINDOWEVENT_EXPOSED) dirty = true;
                Key key;
                if ((e.type == SDL_KEYDOWN || e.type == SDL_KEYUP) && keyOf(e.key.keysym.scancode, key)) {
                    if (e.type == SDL_KEYDOWN && !e.key.repeat) {
                        pressed.push_back(KeyFrame{}.add(key));
                        if (isMovement(key)) held.press(key, e.key.timestamp);
                    }
                    if (e.type == SDL_KEYUP) held.release(key);
                }
                if (e.type == SDL_KEYDOWN && e.key.keysym.scancode == SDL_SCANCODE_ESCAPE) running = false;
            } while (SDL_PollEvent(&e));
        }
        if (!running) break;

        // One key frame per rendered frame: a queued press, else what acts as held.
        KeyFrame frame;
        if (!pressed.empty()) {
            frame = pressed.front();
            pressed.pop_front();
        } else {
            frame = held.acting(SDL_GetTicks(), holdWait);
        }
        if (frame.keys != 0) {
            state = stepControls(state, frame);
            ++keyFrames;
            dirty = true;
        }
        if (!dirty) continue;
        dirty = false;

        const auto start = std::chrono::steady_clock::now();
        const ColorTarget& image = scene.render(pipeline, state);
        lastMs = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
        // The same bytes writePng stores: D3D11's FLOAT -> UNORM8, opaque alpha.
        for (int y = 0; y < h; ++y)
            for (int x = 0; x < w; ++x) {
                const Rgba& c = image.at(x, y);
                uint8_t* p = &bytes[(size_t(y) * size_t(w) + size_t(x)) * 4];
                p[0] = floatToUnorm8(c.r), p[1] = floatToUnorm8(c.g), p[2] = floatToUnorm8(c.b), p[3] = 255;
            }
        SDL_UpdateTexture(win.texture, nullptr, bytes.data(), w * 4);
        SDL_RenderClear(win.renderer);
        SDL_RenderCopy(win.renderer, win.texture, nullptr, nullptr);
        SDL_RenderPresent(win.renderer);

        char title[256];
        const CameraPose& p = state.pose;
        std::snprintf(title, sizeof title, "tileshade - %s - tess %g%s - camera %.3g,%.3g,%.3g,%.4g,%.4g - keys %lld - %.1f ms",
                      viewTitle(state.view), state.tessFactor, state.showNormals ? " - normals" : "", p.position.x,
                      p.position.y, p.position.z, p.yawDegrees, p.pitchDegrees, keyFrames, lastMs);
        SDL_SetWindowTitle(win.window, title);
    }
    (void)err;
    return 0;
}

}  // namespace ts::app
